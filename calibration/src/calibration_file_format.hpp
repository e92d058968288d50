// Private to probecal::calibration: spellings shared by the calibration file writer and reader.
#pragma once

#include <string_view>

namespace probecal::calibration::file_format {

inline constexpr std::string_view kAngleConvention =
    "body axes x forward, y starboard, z down; U_r = probe velocity relative to air; "
    "[u,v,w] = |U_r| [1, tan(beta), tan(alpha)] / sqrt(1 + tan^2 alpha + tan^2 beta)";
inline constexpr std::string_view kBasis = "legendre-total-degree";

}  // namespace probecal::calibration::file_format
