// What a calibration report shows, gathered from the probe library: the probe, the version's
// record and complete document (conditions, surfaces, validation, uncertainty, provenance), and
// the measured points of the sweeps it was fitted from (the grid and the held-out points).
// Rendering is the ui library's (same plot code as the GUI); this is the data only.
#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include "probecal/calibration/calibration_file.hpp"
#include "probecal/calibration/probe_store.hpp"
#include "probecal/calibration/sweep_point.hpp"

namespace probecal::calibration {

struct CalibrationReportData {
  ProbeRecord probe;
  CalibrationRecord record;
  CalibrationDocument document;
  std::vector<SweepPoint> points;  // of every sweep of the version (empty for PCF imports)
  std::vector<SweepRecord> sweeps;
};

// `version` empty: the latest. Errors name the probe and version.
Result<CalibrationReportData> LoadCalibrationReport(ProbeStore& store, std::string_view probe,
                                                    std::optional<int> version = {});

}  // namespace probecal::calibration
