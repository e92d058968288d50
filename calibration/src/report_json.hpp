// JSON forms of validation reports and fit summaries, shared by the calibration file and the
// `fit --json` output so both spell the statistics the same way.
#pragma once

#include <nlohmann/json.hpp>

#include "probecal/calibration/fit.hpp"
#include "probecal/core/json_reader.hpp"
#include "probecal/core/validation.hpp"

namespace probecal::calibration::report_json {

nlohmann::json StatsToJson(const ErrorStats& s);
nlohmann::json ValidationToJson(const ValidationReport& r);
nlohmann::json SpeedReportToJson(const SpeedFitReport& r);
nlohmann::json OrdersToJson(const std::array<int, kSurfaceOutputCount>& orders);

Result<ErrorStats> StatsFromJson(const json_support::Reader& rd, const nlohmann::json& j,
                                 const std::string& path);
Result<ValidationReport> ValidationFromJson(const json_support::Reader& rd, const nlohmann::json& j,
                                            const std::string& path);
Result<SpeedFitReport> SpeedReportFromJson(const json_support::Reader& rd, const nlohmann::json& j,
                                           const std::string& path);

}  // namespace probecal::calibration::report_json
