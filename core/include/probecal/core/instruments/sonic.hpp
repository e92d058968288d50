// The sonic anemometer CSV file (our format, docs/flight-files.md): the ground reference wind
// a flight is compared against, in ENU (u eastward, v northward, w upward), m/s.
//
//   # probecal.sonic v1
//   # height_m: 10.0          (optional; also # site: ..., other `# key: value` lines kept)
//   time,u_mps,v_mps,w_mps[,t_k|t_degc]        time ISO 8601 UTC: 2026-06-01T12:00:00.050Z
//   time_unix_s,u_mps,v_mps,w_mps[,t_k|t_degc] time as Unix seconds
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "probecal/core/error.hpp"
#include "probecal/core/flight/streams.hpp"

namespace probecal::instruments {

struct SonicFile {
  flight::SonicSeries series;  // temperature in K whatever the file's unit
  std::optional<double> height_m;
  std::string site;
  std::vector<std::pair<std::string, std::string>> metadata;  // every `# key: value` line
};

// Errors carry Error::line (and the line's Error::offset): no magic line, a bad header, a
// non-numeric field or a bad time (column named), time not strictly increasing.
Result<SonicFile> ReadSonicFile(std::string_view bytes);
Result<flight::SonicSeries> ReadSonicCsv(std::string_view bytes);

enum class SonicTimeFormat { kIso8601, kUnixSeconds };
enum class SonicTemperatureUnit { kKelvin, kCelsius };

struct SonicWriteOptions {
  SonicTimeFormat time_format = SonicTimeFormat::kIso8601;  // ISO to 1 ms, Unix to 1 us
  SonicTemperatureUnit temperature_unit = SonicTemperatureUnit::kKelvin;
  std::optional<double> height_m;
  std::string site;
  [[nodiscard]] Status Validate() const;  // height finite; site a single line
};

// u, v, w and the temperature to 1 mm/s and 1 mK; the temperature column when the series has one.
std::string WriteSonicCsv(const flight::SonicSeries& series, const SonicWriteOptions& options = {});

}  // namespace probecal::instruments
