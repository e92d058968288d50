// Non-dimensional five-hole-probe coefficients.
//
// Treaster & Yocum (1978), in the roles of PortMap (paper 000 Eqs. 1-4; its Eq. 2 prints P2 - P5
// where the pitch pair P4 - P5 is meant):
//     Pbar = (P_right + P_left + P_down + P_up) / 4,   D = P_centre - Pbar
//     Cp_yaw = (P_right - P_left) / D,   Cp_pitch = (P_down - P_up) / D
//     Cp_total = (P_centre - P0) / D,    Cp_static = (Pbar - Ps) / D
// D collapses towards zero (and changes sign) once the cone angle approaches the side-hole angle,
// which is why wide-angle work uses a denominator built from the lower hole of each opposite pair:
//     Pbar_w = (min(P_right, P_left) + min(P_down, P_up)) / 2,   D_w = P_centre - Pbar_w
// with the same four formulas (Pbar_w in place of Pbar). D_w grows with the cone angle because the
// leeward holes fall into suction while the centre hole stays near total pressure.
#pragma once

#include <string_view>

#include "probecal/core/error.hpp"

namespace probecal {

enum class CoefficientDefinition { kTreasterYocum, kWideAngle };

std::string_view ToString(CoefficientDefinition definition);  // "treaster-yocum" | "wide"
Result<CoefficientDefinition> ParseCoefficientDefinition(std::string_view text);

// Hole pressures by role, all against one common reference (any unit, but one unit).
struct HolePressures {
  double centre = 0.0;
  double right = 0.0;
  double left = 0.0;
  double down = 0.0;
  double up = 0.0;
};

struct ProbeCoefficients {
  double cp_yaw = 0.0;
  double cp_pitch = 0.0;
  double side_mean = 0.0;    // Pbar (or Pbar_w)
  double denominator = 0.0;  // D (or D_w), same unit as the pressures
};

ProbeCoefficients ComputeCoefficients(CoefficientDefinition definition, const HolePressures& p);

inline double CpTotal(const ProbeCoefficients& c, double centre, double total_pressure) {
  return (centre - total_pressure) / c.denominator;
}
inline double CpStatic(const ProbeCoefficients& c, double static_pressure) {
  return (c.side_mean - static_pressure) / c.denominator;
}

struct TotalStatic {
  double total = 0.0;   // P0
  double static_ = 0.0; // Ps
};

// Inverts the Cp_total / Cp_static definitions.
inline TotalStatic ReconstructTotalStatic(const ProbeCoefficients& c, double centre, double cp_total,
                                          double cp_static) {
  return TotalStatic{centre - cp_total * c.denominator, c.side_mean - cp_static * c.denominator};
}

}  // namespace probecal
