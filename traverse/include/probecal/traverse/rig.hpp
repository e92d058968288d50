// A rig opened from its configuration: the pitch/yaw traverse with its controller driver, the
// pressure scanner with its driver, the channel map, and helpers for the bench checks of
// `probecal rig` (connect, sample for a while and convert to pressures).
#pragma once

#include <memory>
#include <stop_token>

#include "probecal/core/clock.hpp"
#include "probecal/core/error.hpp"
#include "probecal/traverse/channel_map.hpp"
#include "probecal/traverse/pitch_yaw_traverse.hpp"
#include "probecal/traverse/pressure_scanner.hpp"
#include "probecal/traverse/rig_config.hpp"

namespace probecal::traverse {

struct Rig {
  std::unique_ptr<PitchYawTraverse> traverse;
  std::unique_ptr<PressureScanner> scanner;
  ChannelMap channels;
  ScanConfig scan;
  AmbientSection ambient;
  std::string name;
};

// Builds the drivers (the traverse port is opened here, the scanner's in Connect).
Result<Rig> OpenRig(const RigConfig& config, std::shared_ptr<Clock> clock);

// Connects the traverse and the scanner and configures the scan.
Status ConnectRig(Rig& rig);

// Appends the frames of `from` to `to` (flags and missing frames combined).
void AppendSamples(RigSamples& to, const RigSamples& from);

// Continuous sampling for work that reads several stretches in a row (settling windows and
// dwell chunks of one point): StartSampling once, ReadSamples for each stretch (whole blocks,
// contiguous frames), StopSampling at the end. A failed read stops the scan.
Status StartSampling(Rig& rig);
Result<RigSamples> ReadSamples(Rig& rig, double seconds, std::stop_token stop = {});
Status StopSampling(Rig& rig);

// Scans for `seconds` (whole blocks) and converts to pressures; frames are appended in order.
// Gaps, overflows and saturation are reported in the result's flags.
Result<RigSamples> SampleRig(Rig& rig, double seconds, std::stop_token stop = {});

}  // namespace probecal::traverse
