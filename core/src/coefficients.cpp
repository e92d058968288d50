#include "probecal/core/coefficients.hpp"

#include <algorithm>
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
  if (definition == CoefficientDefinition::kWideAngle) {
    c.side_mean = 0.5 * (std::min(p.right, p.left) + std::min(p.down, p.up));
  } else {
    c.side_mean = 0.25 * (p.right + p.left + p.down + p.up);
  }
  c.denominator = p.centre - c.side_mean;
  c.cp_yaw = (p.right - p.left) / c.denominator;
  c.cp_pitch = (p.down - p.up) / c.denominator;
  return c;
}

}  // namespace probecal
