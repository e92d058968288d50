// Private to the export area: what the CSV and MATLAB codecs share. Numbers in shortest
// round-trip form (so a value read back is the same double), the term order of the polynomial
// surfaces as explicit exponent pairs, and the names of the validation statistics.
#pragma once

#include <array>
#include <charconv>
#include <cmath>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "probecal/core/polynomial_surface.hpp"

namespace probecal::calibration::export_format {

// Shortest decimal that reads back as the same double; "nan", "inf", "-inf" otherwise.
inline std::string FormatDouble(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc{} ? std::string(buf, end) : std::string("nan");
}

// (i, j) of term k: the surface term is P_i(s) * P_j(t). By total degree d = 0..order, within a
// degree j = 0..d and i = d - j (polynomial_surface.hpp).
inline std::vector<std::pair<int, int>> TermExponents(int order) {
  std::vector<std::pair<int, int>> terms;
  for (int d = 0; d <= order; ++d) {
    for (int j = 0; j <= d; ++j) terms.emplace_back(d - j, j);
  }
  return terms;
}

// The validated quantities of a ValidationReport, in file order.
inline constexpr std::array<std::string_view, 3> kQuantities = {"alpha_deg", "beta_deg", "q_rel"};

}  // namespace probecal::calibration::export_format

// Early return of an error inside functions returning Result/Status (no monadic ops in GCC 12).
#define PROBECAL_EXPORT_TRY(expr)                                     \
  do {                                                                \
    if (auto ok_ = (expr); !ok_) return std::unexpected(ok_.error()); \
  } while (false)
// Declares `name` = the Result of `expr`, returning its error if it has one.
#define PROBECAL_EXPORT_GET(name, expr) \
  auto name = (expr);                   \
  if (!name) return std::unexpected(name.error())
