// A real probe for the simulator: the calibration points of an Aeroprobe PCF file replayed as
// (P_hole - Ps)/q by role (traverse::CalibrationReplayProbe), so a simulated sweep measures what
// that probe measured in its wind tunnel.
#pragma once

#include <filesystem>
#include <memory>

#include "probecal/core/error.hpp"
#include "probecal/traverse/probe_in_tunnel.hpp"

namespace probecal::calibration {

Result<std::shared_ptr<const traverse::ProbeModel>> ReplayProbeFromPcf(
    const std::filesystem::path& path);

}  // namespace probecal::calibration
