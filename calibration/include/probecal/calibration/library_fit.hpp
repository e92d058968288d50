// The input of a fit of a library probe: its chosen sweeps (every complete one by default),
// repeated sweeps at one nominal speed (Mach within 0.005) pooled into one speed, with the
// per-point scatter for the uncertainty propagation and the sources for the provenance. Shared
// by `probecal fit --probe` and the GUI's Fit panel, which then fit, judge and store as they like.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "probecal/calibration/calibration_points.hpp"
#include "probecal/calibration/calibration_uncertainty.hpp"
#include "probecal/calibration/probe_store.hpp"
#include "probecal/core/probe.hpp"

namespace probecal::calibration {

struct LibraryFitInput {
  ProbeRecord probe;
  ProbeDescription description;
  std::vector<SpeedData> speeds;                   // ascending nominal Mach
  std::vector<std::vector<PointScatter>> scatter;  // per speed, per fit point
  std::vector<std::int64_t> sweep_ids;
  std::vector<std::string> sources;  // "<db>#sweep=N"
  std::vector<std::string> notes;    // e.g. points skipped for incomplete pressures
};

// `sweep_ids` empty: every complete sweep of the probe. An unknown probe or sweep, or no
// complete sweep, is a kInvalidArgument error naming it.
Result<LibraryFitInput> GatherSweepsForFit(ProbeStore& store, std::string_view probe_name,
                                           const std::vector<std::int64_t>& sweep_ids = {});

}  // namespace probecal::calibration
