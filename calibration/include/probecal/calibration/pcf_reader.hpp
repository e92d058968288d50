// Reader for Aeroprobe "PCF" (Pitot Calibration File) wind-tunnel calibrations: `Key=Value` header
// lines (NHL of them, the column header included), then tab-separated rows: the first CalPts rows
// are calibration points, the last TstPts independent validation points. Pressures are gauge
// against the free-jet static Ps (Ps itself is absolute); units come from the column headers.
// Both real encodings are read (REFERENCE 4.1): NASA (LF, trailing tabs, fixed-width numbers) and
// Makani (CRLF, tab-padded header, quoted or renamed "Ps"/"Po", "Ts"/"To" columns); columns are
// taken by position. Pure: bytes in, a PcfFile or an Error naming the file and line out.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "probecal/core/error.hpp"

namespace probecal::calibration {

struct PcfPoint {
  double cone_deg = 0.0;            // Theta
  double roll_deg = 0.0;            // Phi
  std::array<double, 6> port_pa{};  // P1..P6 (NP of them), Pa gauge re Ps; unused entries 0
  double total_pa = 0.0;            // Pt, Pa gauge re Ps: the reference dynamic (impact) pressure
  double static_abs_pa = 0.0;       // Ps, Pa absolute
  double temperature_k = 0.0;       // Ts
  std::int64_t line = 0;            // where it came from, for messages
};

struct PcfFile {
  std::string source;  // file name used in messages
  std::vector<std::pair<std::string, std::string>> header;
  std::string serial;
  std::string date;
  std::string facility;
  std::string port_numbering;
  double mach_nominal = 0.0;
  int ports = 0;  // NP
  std::vector<PcfPoint> calibration;
  std::vector<PcfPoint> validation;
  std::vector<std::string> warnings;  // tolerated irregularities, "file:line: what"
};

Result<PcfFile> ParsePcf(std::string_view bytes, std::string_view source_name);
Result<PcfFile> ReadPcfFile(const std::filesystem::path& path);

}  // namespace probecal::calibration
