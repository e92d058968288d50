// The probecal calibration file: one JSON document per probe calibration version, read by the
// flight pipeline. Schema "probecal.calibration", version 1, documented in
// docs/calibration-file.md. Doubles are written in shortest round-trip form, so a calibration
// read back applies bit-for-bit like the one that was written. NaN is written as null.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "probecal/calibration/calibration_uncertainty.hpp"
#include "probecal/calibration/fit.hpp"
#include "probecal/core/error.hpp"
#include "probecal/core/probe_calibration.hpp"
#include "probecal/core/validation.hpp"

namespace probecal::calibration {

inline constexpr std::string_view kCalibrationSchema = "probecal.calibration";
inline constexpr int kCalibrationSchemaVersion = 1;

struct SourceFile {
  std::string path;
  std::string sha256;  // hex, lower case; empty when unknown
  std::uint64_t bytes = 0;
};

struct Provenance {
  std::vector<SourceFile> sources;
  std::string created_utc;  // ISO 8601, e.g. 2026-12-12T14:00:00Z
  std::string software;     // "probecal 0.1.0"
  std::string command;      // the command line that made it
};

struct CalibrationDocument {
  ProbeCalibration calibration;
  std::optional<ValidationReport> validation;  // pooled over all speeds
  std::vector<SpeedFitReport> speed_reports;
  std::vector<std::string> warnings;
  Provenance provenance;
  // Monte Carlo uncertainty of the fit over the angle plane (calibration_uncertainty.hpp), when
  // it was computed. Optional member "uncertainty" of the JSON file.
  std::optional<UncertaintyMap> uncertainty;
};

CalibrationDocument MakeDocument(const FitResult& fit, Provenance provenance);

std::string WriteCalibrationJson(const CalibrationDocument& document);
Result<CalibrationDocument> ParseCalibrationJson(std::string_view bytes, std::string_view source);
Result<CalibrationDocument> ReadCalibrationFile(const std::filesystem::path& path);

// The `probecal fit --json` summary: probe (its library name, else the serial), serial, n_fit,
// n_validation, orders, validation (alpha_deg, beta_deg, q_rel with rmse/max/p95/bias/n),
// per-speed reports, gate and warnings.
std::string FitSummaryJson(const FitResult& fit, std::string_view calibration_path,
                           std::string_view probe_name = {});

}  // namespace probecal::calibration
