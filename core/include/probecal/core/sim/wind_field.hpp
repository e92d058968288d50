// The known wind field of the synthetic flight: a mean profile (speed and from-direction at a
// reference height, linear or power-law shear, linear veer, a mean vertical wind) plus frozen
// turbulence advected by the mean wind at the reference height.
//
// Turbulence is a sum of random Fourier modes u(x, t) = sum_n b_n cos(k_n . (x - U_adv t) + phi_n)
// with |k_n| log-spaced between 0.1 / L and 2 pi / min_wavelength, directions uniform on the
// sphere, and mode energies from the von Karman spectrum E(k) ~ (kL)^4 / (1 + (kL)^2)^(17/6), whose
// inertial range falls as k^(-5/3). The isotropic, divergence-free mode set is whitened (its
// space-averaged covariance made exactly the identity) and then shaped by the square root of the
// requested Reynolds-stress tensor of the mean-wind frame (u1 downwind, u2 crosswind to the left,
// u3 up; <u1 u3> the requested covariance), so the space average of u u^T is exactly the request.
// Positions are NED metres from the trajectory centre (down = -height above ground).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "probecal/core/error.hpp"
#include "probecal/core/sim/options.hpp"

namespace probecal::sim {

class WindField {
 public:
  // Validates `options` and draws the modes from `seed`.
  static Result<WindField> Create(const WindOptions& options, std::uint64_t seed);

  // Mean wind (NED, m/s) at `height_m` above ground.
  [[nodiscard]] Eigen::Vector3d Mean(double height_m) const;
  // Turbulent part (NED) at NED position `x` and time `t_s` (s since the start of the flight).
  [[nodiscard]] Eigen::Vector3d Turbulence(const Eigen::Vector3d& x, double t_s) const;
  // Mean + turbulence.
  [[nodiscard]] Eigen::Vector3d At(const Eigen::Vector3d& x, double t_s) const {
    return Mean(-x.z()) + Turbulence(x, t_s);
  }
  // Unit vectors of the mean-wind frame in NED: downwind, crosswind (left), up.
  [[nodiscard]] Eigen::Matrix3d MeanWindFrame() const { return frame_; }
  [[nodiscard]] Eigen::Vector3d advection() const { return advection_; }
  [[nodiscard]] std::size_t modes() const { return kx_.size(); }

 private:
  WindOptions options_;
  Eigen::Matrix3d frame_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d advection_ = Eigen::Vector3d::Zero();
  // Modes as structure of arrays; omega_ = k . U_adv.
  std::vector<double> kx_, ky_, kz_, omega_, phase_, bx_, by_, bz_;
};

}  // namespace probecal::sim
