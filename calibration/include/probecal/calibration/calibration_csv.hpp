// The calibration as one human-readable CSV file for the flight pipeline (format
// "probecal.calibration.csv", version 1, docs/export-formats.md): metadata, then one section per
// table (speeds, polynomial surfaces with one row per coefficient term and its exponents,
// cross-validation, local points and settings, validation, sources), closed by "[end]".
// It carries everything the JSON calibration file does: numbers are written in shortest
// round-trip form, so an imported calibration applies bit-for-bit like the exported one.
// Pure codec (bytes in, bytes out) plus file helpers; errors name the file and the line.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "probecal/calibration/calibration_file.hpp"
#include "probecal/core/error.hpp"

namespace probecal::calibration {

std::string WriteCalibrationCsv(const CalibrationDocument& document);
Result<CalibrationDocument> ParseCalibrationCsv(std::string_view bytes, std::string_view source);

// File forms: the write is atomic (a failed export leaves no file behind).
Status WriteCalibrationCsvFile(const CalibrationDocument& document,
                               const std::filesystem::path& path);
Result<CalibrationDocument> ReadCalibrationCsvFile(const std::filesystem::path& path);

}  // namespace probecal::calibration
