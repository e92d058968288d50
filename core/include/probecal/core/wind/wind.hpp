// The wind equation: paper 001 Eq. 12 with the corrections of REFERENCE 0.1,
//     U = U_S + L_IB (omega_B x r_B) - L_IB L_BA U_r
// U the wind and U_S the INS velocity (NED, w.r.t. the ground), omega_B = (p, q, r) the body
// rates (not Euler-angle rates), r_B the lever arm from the INS to the probe tip in body axes,
// U_r = U_S - U the probe's velocity relative to the air in probe axes (u, v, w of
// apply_calibration.hpp's FlowSolution: u > 0 forward), L_BA the probe mounting
// (rotations.hpp). Vectorised over arrays; outputs keep their capacity (no allocation per
// sample, none at all once sized).
//
// Products, meteorological: ENU components (eastward, northward, upward), the horizontal speed
// and the direction the wind comes FROM in degrees clockwise from north, in [0, 360) (a wind
// from the north, blowing south, is 0; from the west, 270); NaN when the horizontal wind is
// exactly zero or an input is NaN.
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "probecal/core/error.hpp"
#include "probecal/core/wind/rotations.hpp"

namespace probecal::wind {

struct WindInputs {
  std::span<const double> vn, ve, vd;                     // INS velocity, NED, m/s
  std::span<const double> yaw_deg, pitch_deg, roll_deg;   // 3-2-1 attitude
  std::span<const double> p_rad_s, q_rad_s, r_rad_s;      // body rates; may all be empty when
                                                          // the lever arm is zero
  std::span<const double> u, v, w;                        // U_r in probe axes, m/s
  Eigen::Vector3d lever_arm_m = Eigen::Vector3d::Zero();  // INS -> probe tip, body axes
  ProbeMounting mounting;

  [[nodiscard]] std::size_t size() const { return vn.size(); }
};

struct WindOutputs {
  std::vector<double> north, east, down;            // wind, NED, m/s
  std::vector<double> eastward, northward, upward;  // wind, ENU, m/s
  std::vector<double> speed;                        // horizontal, m/s
  std::vector<double> from_direction_deg;           // [0, 360)

  void Resize(std::size_t n);
  [[nodiscard]] std::size_t size() const { return north.size(); }
};

// Resizes `out` to the input length (capacity kept) and fills it.
Status ComputeWind(const WindInputs& in, WindOutputs& out);

// The meteorological direction the horizontal wind (east, north) comes from, [0, 360) degrees.
double FromDirectionDeg(double east, double north);

}  // namespace probecal::wind
