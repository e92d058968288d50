// Private to the export area: the report part of the MATLAB reader (validation, speed reports,
// warnings, provenance), in calibration_mat_read_reports.cpp.
#pragma once

#include <string>

#include "mat_support.hpp"
#include "probecal/calibration/calibration_file.hpp"

namespace probecal::calibration::mat_read {

// Fills validation, speed_reports, warnings and provenance of `document` from the top-level
// struct `top` (MATLAB path `path`).
Status ReadReports(const mat::Reader& reader, matvar_t* top, const std::string& path,
                   CalibrationDocument& document);

}  // namespace probecal::calibration::mat_read
