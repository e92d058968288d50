// The tabular input and output of `probecal apply` (format in docs/apply-input.md).
//
// Input: delimited text (comma, tab or semicolon, guessed from the header), '#' comment lines
// allowed before the header. Columns by header name, units in brackets:
//   P1[u] .. P5[u]   hole pressures by hole number (mapped to roles by the probe's PortMap), all
//                    against one common reference; u one of Pa hPa kPa mbar bar Torr mmHg inH2O
//                    psi atm. Required.
//   Pref[u]          absolute pressure of that reference (optional).
//   T[C] or T[K]     static air temperature (optional).
//   RH[%]            relative humidity in percent (optional).
// Any other column is copied to the output unchanged. Errors name the file, line and column.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "probecal/core/apply_calibration.hpp"
#include "probecal/core/error.hpp"
#include "probecal/core/probe.hpp"

namespace probecal::calibration {

struct PressureTable {
  std::array<std::vector<double>, 5> hole_pa;  // [hole number - 1][row], Pa
  std::vector<double> reference_abs_pa;        // empty when the column is absent
  std::vector<double> temperature_k;
  std::vector<double> relative_humidity;
  std::vector<std::string> passthrough_headers;       // as written in the input
  std::vector<std::vector<std::string>> passthrough;  // [column][row]
  std::size_t rows = 0;
};

Result<PressureTable> ParsePressureTable(std::string_view bytes, std::string_view source);

// The longest header line a table may have, and its check on the first bytes of a file: a
// 200 MB one-line file is refused from its first 64 KiB, before it is read (issue 17).
inline constexpr std::size_t kMaxTableHeaderBytes = 64 * 1024;
Status CheckFirstLineLength(std::string_view first_bytes, std::string_view source);

// Hole pressures by role (the table must outlive the series).
PressureSeries SeriesFor(const PressureTable& table, const PortMap& ports);

// Output CSV: pass-through columns, then alpha[deg], beta[deg], q[Pa], Ps[Pa], P0[Pa],
// Ps_abs[Pa] (only when Pref was given), U[m/s], u[m/s], v[m/s], w[m/s], flags.
std::string FormatFlowTable(const PressureTable& table, const FlowSolution& flow);

// Shortest text that reads back to the same double; "nan" for NaN.
std::string FormatNumber(double value);

}  // namespace probecal::calibration
