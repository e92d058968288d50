// SPDX-License-Identifier: GPL-3.0-or-later
// The five-hole probe: an analytic pressure model of a hemispherical tip (reduced potential flow
// with a smooth separated-flow floor, hole half-angle ~42 deg, small manufacturing asymmetries),
// and the Aeroprobe PCF calibration file of that model.
#pragma once

#include <array>
#include <string>

#include "common.hpp"

namespace indep {

class ProbeModel {
 public:
  ProbeModel();
  // Pressure coefficients (P_i - P_static) / impact pressure of holes 1..5 (centre, right, left,
  // down, up) for the unit direction e of the probe's velocity relative to the air, probe axes.
  std::array<double, 5> Cp(const Vec3& e) const;
  double CpShankStatic(const Vec3& e) const;  // P6 of the PCF
  // Writes a PCF (NASA fixed-width layout, LF, Torr gauge re Ps) of this model.
  std::string WritePcf(uint64_t seed, int64_t cal_unix_s, bool noise) const;

 private:
  double HoleCp(double incidence) const;
  std::array<Vec3, 5> normal_;
};

}  // namespace indep
