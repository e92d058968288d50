// SPDX-License-Identifier: GPL-3.0-or-later
// Dryden turbulence (MIL-F-8785C / MIL-HDBK-1797 transfer functions) driven by white noise
// along the flight path, in the mean-wind frame (u along the mean wind, v to its left, w up),
// with correlated driving noises of u and w for a negative u'w' covariance.
#pragma once

#include "common.hpp"
#include "scenario.hpp"

namespace indep {

class DrydenTurbulence {
 public:
  DrydenTurbulence(const TurbulenceParams& p, double wind_to_rad, uint64_t seed);
  // Advance by h seconds at airspeed V and height above ground; returns the gust velocity NED.
  Vec3 Step(double h, double airspeed, double height);
  Vec3 Current() const { return current_; }

 private:
  struct Second {  // (1 + sqrt(3) tau s) / (1 + tau s)^2, unit white-noise input
    double x1 = 0.0, x2 = 0.0;
    double Step(double h, double tau, double noise);
  };
  TurbulenceParams p_;
  double cos_, sin_;
  Rng rng_;
  double xu_ = 0.0;
  Second v_, w_;
  Vec3 current_ = Vec3::Zero();
};

}  // namespace indep
