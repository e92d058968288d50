#include "probecal/core/sim/wind_field.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "probecal/core/units.hpp"
#include "random.hpp"

namespace probecal::sim {
namespace {

// Symmetric square root of a positive semi-definite matrix (and its inverse, for whitening).
Eigen::Matrix3d SymmetricPower(const Eigen::Matrix3d& m, double power) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m);
  Eigen::Vector3d d = eig.eigenvalues();
  for (int i = 0; i < 3; ++i) d[i] = d[i] > 0.0 ? std::pow(d[i], power) : 0.0;
  return eig.eigenvectors() * d.asDiagonal() * eig.eigenvectors().transpose();
}

double VonKarman(double k, double length) {
  const double kl = k * length;
  return std::pow(kl, 4.0) / std::pow(1.0 + kl * kl, 17.0 / 6.0);
}

}  // namespace

Result<WindField> WindField::Create(const WindOptions& options, std::uint64_t seed) {
  if (auto s = options.Validate(); !s) return std::unexpected(s.error());
  WindField field;
  field.options_ = options;
  // Mean-wind frame at the reference height.
  const double from = units::DegToRad(options.from_direction_deg);
  const Eigen::Vector3d downwind(-std::cos(from), -std::sin(from), 0.0);
  const Eigen::Vector3d up(0.0, 0.0, -1.0);
  field.frame_.col(0) = downwind;
  field.frame_.col(1) = up.cross(downwind);
  field.frame_.col(2) = up;
  field.advection_ = field.Mean(options.reference_height_m);

  const TurbulenceOptions& t = options.turbulence;
  if (!t.enabled) return field;
  detail::Rng rng(seed, detail::kTurbulenceStream);
  const double length = t.integral_length_m;
  const double k_min = 0.1 / length;
  const double k_max = 2.0 * std::numbers::pi / t.min_wavelength_m;
  const double ratio = std::log(k_max / k_min);
  const auto modes = static_cast<std::size_t>(t.shells) * t.directions_per_shell;
  std::vector<Eigen::Vector3d> k_vec(modes), amp(modes);
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  std::size_t n = 0;
  for (int shell = 0; shell < t.shells; ++shell) {
    const double k_lo = k_min * std::exp(ratio * shell / t.shells);
    const double k_hi = k_min * std::exp(ratio * (shell + 1) / t.shells);
    // Directions of a shell: a Fibonacci lattice on the sphere (evenly spread, so each shell is
    // nearly isotropic on its own) under a random rotation.
    const double qw = rng.Normal(), qx = rng.Normal(), qy = rng.Normal(), qz = rng.Normal();
    Eigen::Quaterniond spin(qw, qx, qy, qz);
    spin.normalize();
    for (int d = 0; d < t.directions_per_shell; ++d, ++n) {
      const double k = k_lo * std::exp(std::log(k_hi / k_lo) * rng.Uniform());
      const double cz = 1.0 - (2.0 * d + 1.0) / t.directions_per_shell;
      const double az = 2.0 * std::numbers::pi * d / std::numbers::phi;
      const double sz = std::sqrt(std::max(0.0, 1.0 - cz * cz));
      const Eigen::Vector3d dir = spin * Eigen::Vector3d(sz * std::cos(az), sz * std::sin(az), cz);
      Eigen::Vector3d e1 = dir.unitOrthogonal();
      const Eigen::Vector3d e2 = dir.cross(e1);
      const double psi = 2.0 * std::numbers::pi * rng.Uniform();
      const Eigen::Vector3d a_dir = std::cos(psi) * e1 + std::sin(psi) * e2;
      // Energy of the shell, shared by its directions: a^2 / 2 per mode = E(k) dk / N.
      const double energy = VonKarman(k, length) * (k_hi - k_lo) / t.directions_per_shell;
      k_vec[n] = k * dir;
      amp[n] = std::sqrt(2.0 * energy) * a_dir;
      covariance += 0.5 * amp[n] * amp[n].transpose();
      field.phase_.push_back(2.0 * std::numbers::pi * rng.Uniform());
    }
  }
  // Requested Reynolds stresses in the mean-wind frame -> NED shaping matrix.
  Eigen::Matrix3d stress = Eigen::Matrix3d::Zero();
  stress(0, 0) = t.sigma_u_mps * t.sigma_u_mps;
  stress(1, 1) = t.sigma_v_mps * t.sigma_v_mps;
  stress(2, 2) = t.sigma_w_mps * t.sigma_w_mps;
  stress(0, 2) = stress(2, 0) = t.uw_covariance_m2_s2;
  const Eigen::Matrix3d shape =
      field.frame_ * SymmetricPower(stress, 0.5) * SymmetricPower(covariance, -0.5);
  for (std::size_t i = 0; i < modes; ++i) {
    const Eigen::Vector3d b = shape * amp[i];
    field.kx_.push_back(k_vec[i].x());
    field.ky_.push_back(k_vec[i].y());
    field.kz_.push_back(k_vec[i].z());
    field.omega_.push_back(k_vec[i].dot(field.advection_));
    field.bx_.push_back(b.x());
    field.by_.push_back(b.y());
    field.bz_.push_back(b.z());
  }
  return field;
}

Eigen::Vector3d WindField::Mean(double height_m) const {
  const WindOptions& o = options_;
  const double z = std::max(height_m, 0.1);
  double speed = o.speed_mps;
  if (o.shear == ShearProfile::kLinear) {
    speed = std::max(0.0, o.speed_mps + o.shear_per_s * (z - o.reference_height_m));
  } else {
    speed = o.speed_mps * std::pow(z / o.reference_height_m, o.shear_exponent);
  }
  const double from =
      units::DegToRad(o.from_direction_deg + o.veer_deg_per_m * (z - o.reference_height_m));
  return {-speed * std::cos(from), -speed * std::sin(from), -o.mean_vertical_mps};
}

// cos(x) for any x: reduced to [-pi, pi] with the round-to-nearest trick (vectorisable, no libm
// call), then a Taylor polynomial to x^24 (|error| < 2e-12 on [-pi, pi]).
inline double FastCos(double x) {
  constexpr double kInvTwoPi = 1.0 / (2.0 * std::numbers::pi);
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  constexpr double kRound = 0x1.8p52;
  const double turns = (x * kInvTwoPi + kRound) - kRound;
  const double r = x - turns * kTwoPi;
  const double y = r * r;
  // Horner in y of sum (-1)^n y^n / (2n)!, n = 0..12.
  double c = 1.0 / 620448401733239439360000.0;  // 1/24!
  c = c * y - 1.0 / 1124000727777607680000.0;   // 1/22!
  c = c * y + 1.0 / 2432902008176640000.0;      // 1/20!
  c = c * y - 1.0 / 6402373705728000.0;         // 1/18!
  c = c * y + 1.0 / 20922789888000.0;           // 1/16!
  c = c * y - 1.0 / 87178291200.0;              // 1/14!
  c = c * y + 1.0 / 479001600.0;                // 1/12!
  c = c * y - 1.0 / 3628800.0;                  // 1/10!
  c = c * y + 1.0 / 40320.0;                    // 1/8!
  c = c * y - 1.0 / 720.0;                      // 1/6!
  c = c * y + 1.0 / 24.0;
  c = c * y - 0.5;
  return c * y + 1.0;
}

Eigen::Vector3d WindField::Turbulence(const Eigen::Vector3d& x, double t_s) const {
  double u = 0.0, v = 0.0, w = 0.0;
  const std::size_t n = kx_.size();
  const double px = x.x(), py = x.y(), pz = x.z();
  for (std::size_t i = 0; i < n; ++i) {
    const double c = FastCos(kx_[i] * px + ky_[i] * py + kz_[i] * pz - omega_[i] * t_s + phase_[i]);
    u += bx_[i] * c;
    v += by_[i] * c;
    w += bz_[i] * c;
  }
  return {u, v, w};
}

}  // namespace probecal::sim
