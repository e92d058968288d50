// SPDX-License-Identifier: GPL-3.0-or-later
#include "turbulence.hpp"

#include <algorithm>
#include <cmath>

namespace indep {

DrydenTurbulence::DrydenTurbulence(const TurbulenceParams& p, double wind_to_rad, uint64_t seed)
    : p_(p), cos_(std::cos(wind_to_rad)), sin_(std::sin(wind_to_rad)), rng_(seed, 7) {
  if (p_.enabled) xu_ = rng_.Gauss();  // stationary start of the first-order u filter
}

// Controllable canonical form of 1/(1 + tau s)^2 with the output x1 + sqrt(3) tau x2, driven by
// unit-intensity white noise; its output variance is 1/tau, so sigma sqrt(tau) scales it to sigma.
double DrydenTurbulence::Second::Step(double h, double tau, double noise) {
  double tau2 = tau * tau;
  double a2 = (-x1 - 2.0 * tau * x2) / tau2;
  x2 += h * a2 + std::sqrt(h) * noise / tau2;
  x1 += h * x2;
  return std::sqrt(tau) * (x1 + std::sqrt(3.0) * tau * x2);
}

Vec3 DrydenTurbulence::Step(double h, double airspeed, double height) {
  if (!p_.enabled) return current_;
  double v = std::max(airspeed, 5.0);
  double lw = std::clamp(height, 20.0, p_.length_w_max);
  double tau_u = p_.length_uv / v, tau_v = p_.length_uv / v, tau_w = lw / v;
  double nu = rng_.Gauss(), nv = rng_.Gauss(), nx = rng_.Gauss();
  double rho = p_.uw_noise_correlation;
  double nw = rho * nu + std::sqrt(1.0 - rho * rho) * nx;
  // u: 1/(1 + tau s) with gain sqrt(2 tau); exact discretisation of the Ornstein-Uhlenbeck form.
  double a = std::exp(-h / tau_u);
  xu_ = a * xu_ + std::sqrt(1.0 - a * a) * nu;
  double gu = p_.sigma_u * xu_;
  double gv = p_.sigma_v * v_.Step(h, tau_v, nv);
  double gw = p_.sigma_w * w_.Step(h, tau_w, nw);
  // Mean-wind frame -> NED: u along the wind, v to its left, w up.
  current_ = {gu * cos_ + gv * sin_, gu * sin_ - gv * cos_, -gw};
  return current_;
}

}  // namespace indep
