// Storing an Aeroprobe PCF wind-tunnel calibration (pcf_reader.hpp) in the probe library as a
// completed sweep, so factory calibrations and the lab's own rig sweeps are fitted, compared and
// versioned the same way. The whole file is one transaction: it is stored completely or not at
// all, and a file (recognised by its sha256) is stored once per probe.
#pragma once

#include <cstdint>
#include <filesystem>

#include "probecal/calibration/calibration_file.hpp"
#include "probecal/calibration/pcf_reader.hpp"
#include "probecal/calibration/probe_store.hpp"
#include "probecal/core/error.hpp"

namespace probecal::calibration {

// Path, size and sha256 (lower-case hex) of a file, for ImportPcfAsSweep and provenance.
Result<SourceFile> DescribeSourceFile(const std::filesystem::path& path);

// Stores `file` as a sweep of probe `probe_id` with status complete and source "pcf:<path>":
// one SweepPoint per calibration row (PointKind::kGrid), then one per validation row
// (PointKind::kValidation), index in file order. alpha/beta from the cone and roll angles
// (core/flow_angles.hpp), pitch_deg/yaw_deg NaN (a PCF has no stage angles); channels P1..P5 are
// the file's P1..P5 (hole numbers), total = Pt, static = 0, q = Pt (all gauge re Ps), each with
// n = 1 and std/sem NaN; tunnel static_abs_pa, temperature_k and dynamic_pa = Pt. The PCF header
// (serial, Mach, facility, date, ports, all key/value lines, warnings) and the source file go to
// conditions_json. P6 (the body static port of AP Standard probes) has no ChannelRole and is not
// stored. `source.sha256` is required: a second import of the same file into the same probe is
// refused (kInvalidArgument naming the existing sweep), and nothing is written.
Result<SweepRecord> ImportPcfAsSweep(ProbeStore& store, std::int64_t probe_id, const PcfFile& file,
                                     const SourceFile& source);

}  // namespace probecal::calibration
