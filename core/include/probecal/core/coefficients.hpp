// Non-dimensional five-hole-probe coefficients.
//
// Treaster & Yocum (1978), in the roles of PortMap (paper 000 Eqs. 1-4; its Eq. 2 prints P2 - P5
// where the pitch pair P4 - P5 is meant):
//     Pbar = (P_right + P_left + P_down + P_up) / 4,   D = P_centre - Pbar
//     Cp_yaw = (P_right - P_left) / D,   Cp_pitch = (P_down - P_up) / D
//     Cp_total = (P_centre - P0) / D,    Cp_static = (Pbar - Ps) / D
// D collapses towards zero (and changes sign) once the cone angle approaches the side-hole angle:
// the windward side hole then reads as much as the centre. The wide-angle definition replaces Pbar
// by the mean of the lower hole of each opposite pair, which falls into suction on the leeward
// side, so D_w = P_centre - Pbar_w keeps growing with the cone angle:
//     Pbar_w = (smin(P_right, P_left) + smin(P_down, P_up)) / 2
//     smin(a, b) = (a + b)/2 - (sqrt((a - b)^2 + s^2) - s)/2
//     s = kWideSmoothing * sqrt((P_centre - Pbar)^2 + ((P_right - P_left)^2 + (P_down - P_up)^2)/4)
// smin is min(a, b) smoothed over a width s that scales with the pressure spread, so the
// coefficients stay smooth on the axes (a plain min puts a kink there that costs global
// polynomial fits a factor of four on the Aeroprobe data) and D_w = D + O(angle^2) near the axis.
// Numerators and the Cp_total / Cp_static formulas are unchanged, with Pbar_w for Pbar. On a
// potential-flow sphere with 45 deg side holes the Treaster-Yocum denominator falls below 0.1 q
// at ~51 deg cone, the wide one only at 64-67 deg (tests/core/coefficients_test.cpp); see
// docs/calibration-method.md.
#pragma once

#include <string_view>

#include "probecal/core/error.hpp"

namespace probecal {

enum class CoefficientDefinition { kTreasterYocum, kWideAngle };

// Smoothing width of the wide-angle definition, relative to the pressure spread. Smaller keeps
// the range of the plain lower-of-pair definition, larger approaches Treaster-Yocum; 0.5 keeps
// most of the range at Treaster-Yocum accuracy within 20 deg (docs/calibration-method.md).
inline constexpr double kWideSmoothing = 0.5;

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
  double denominator = 0.0;  // D = P_centre - side_mean, same unit as the pressures
};

ProbeCoefficients ComputeCoefficients(CoefficientDefinition definition, const HolePressures& p);

inline double CpTotal(const ProbeCoefficients& c, double centre, double total_pressure) {
  return (centre - total_pressure) / c.denominator;
}
inline double CpStatic(const ProbeCoefficients& c, double static_pressure) {
  return (c.side_mean - static_pressure) / c.denominator;
}

struct TotalStatic {
  double total = 0.0;    // P0
  double static_ = 0.0;  // Ps
};

// Inverts the Cp_total / Cp_static definitions (for either denominator).
inline TotalStatic ReconstructTotalStatic(const ProbeCoefficients& c, double centre,
                                          double cp_total, double cp_static) {
  return TotalStatic{centre - cp_total * c.denominator, c.side_mean - cp_static * c.denominator};
}

}  // namespace probecal
