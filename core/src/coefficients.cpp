#include "probecal/core/coefficients.hpp"

#include <cmath>
#include <string>

namespace probecal {

std::string_view ToString(CoefficientDefinition definition) {
  return definition == CoefficientDefinition::kWideAngle ? "wide" : "treaster-yocum";
}

Result<CoefficientDefinition> ParseCoefficientDefinition(std::string_view text) {
  if (text == "treaster-yocum" || text == "ty") return CoefficientDefinition::kTreasterYocum;
  if (text == "wide" || text == "wide-angle") return CoefficientDefinition::kWideAngle;
  return MakeError(ErrorCode::kInvalidArgument, "unknown coefficient definition '" +
                                                    std::string(text) +
                                                    "' (expected treaster-yocum or wide)");
}

ProbeCoefficients ComputeCoefficients(CoefficientDefinition definition, const HolePressures& p) {
  ProbeCoefficients c;
  c.side_mean = 0.25 * (p.right + p.left + p.down + p.up);
  c.denominator = p.centre - c.side_mean;
  const double dy = p.right - p.left;
  const double dp = p.down - p.up;
  if (definition == CoefficientDefinition::kWideAngle) {
    // Smooth lower-of-each-pair: smin(a, b) = (a + b)/2 - (sqrt((a - b)^2 + s^2) - s)/2.
    const double s =
        kWideSmoothing * std::sqrt(c.denominator * c.denominator + 0.25 * (dy * dy + dp * dp));
    c.side_mean -= 0.25 * (std::sqrt(dy * dy + s * s) + std::sqrt(dp * dp + s * s) - 2.0 * s);
    c.denominator = p.centre - c.side_mean;
  }
  c.cp_yaw = dy / c.denominator;
  c.cp_pitch = dp / c.denominator;
  return c;
}

}  // namespace probecal
