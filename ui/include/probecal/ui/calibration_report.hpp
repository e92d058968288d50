// The calibration report (probecal report calibration): probe and version, conditions per
// speed, the measured grid and the spider, the fitted coefficient surfaces, the validation table
// and error maps, the uncertainty of the fit, and the provenance, drawn with the GUI's plots.
#pragma once

#include <memory>

#include "probecal/calibration/calibration_report.hpp"
#include "probecal/ui/report_writer.hpp"

namespace probecal::ui {

std::unique_ptr<ReportWriter> BuildCalibrationReport(
    const calibration::CalibrationReportData& data);

}  // namespace probecal::ui
