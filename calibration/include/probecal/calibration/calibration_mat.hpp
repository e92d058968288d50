// The calibration as a MATLAB file for the flight pipeline: MAT v5 (zlib-compressed, as MATLAB's
// default "-v7"), written and read through matio. One top-level struct `probecal_calibration`
// (schema "probecal.calibration.mat", version 1; fields and the surface evaluation formula in
// docs/export-formats.md) holding the probe, the coefficient definition, per speed the surfaces
// (orders, exponent matrices, coefficient vectors, input normalisation) or the local points,
// validation statistics and provenance. Doubles are stored as doubles, so an imported
// calibration applies bit-for-bit like the exported one; it carries everything the JSON file
// does. Writing goes to a temporary file beside the target, renamed only when complete.
#pragma once

#include <filesystem>
#include <string_view>

#include "probecal/calibration/calibration_file.hpp"
#include "probecal/core/error.hpp"

namespace probecal::calibration {

inline constexpr std::string_view kMatVariable = "probecal_calibration";
inline constexpr std::string_view kMatSchema = "probecal.calibration.mat";
inline constexpr int kMatSchemaVersion = 1;

Status WriteCalibrationMat(const CalibrationDocument& document, const std::filesystem::path& path);
Result<CalibrationDocument> ReadCalibrationMat(const std::filesystem::path& path);

}  // namespace probecal::calibration
