// SPDX-License-Identifier: GPL-3.0-or-later
// Shared constants, rotations, random numbers, atmosphere, geodesy and time helpers of the
// independent flight generator.
#pragma once

#include <Eigen/Dense>

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>

namespace indep {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kG = 9.80665;
constexpr double kRd = 287.05;   // dry air, J/(kg K)
constexpr double kRv = 461.5;    // water vapour, J/(kg K)
constexpr double kTorr = 133.322368;  // Pa

// L_IB (body -> NED) of 3-2-1 yaw/pitch/roll: R_z(psi) R_y(theta) R_x(phi).
inline Mat3 BodyToNed(double phi, double theta, double psi) {
  return (Eigen::AngleAxisd(psi, Vec3::UnitZ()) * Eigen::AngleAxisd(theta, Vec3::UnitY()) *
          Eigen::AngleAxisd(phi, Vec3::UnitX()))
      .toRotationMatrix();
}

inline double WrapPi(double a) { return std::remainder(a, 2.0 * kPi); }
inline double Wrap360(double deg) {
  double w = std::fmod(deg, 360.0);
  return w < 0 ? w + 360.0 : w;
}
inline double Wrap180(double deg) {
  double w = Wrap360(deg + 180.0) - 180.0;
  return w;
}

// Independent random streams: one per purpose, so that switching the sensor noise off leaves the
// flight (turbulence, schedules) unchanged.
inline uint64_t SplitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

class Rng {
 public:
  Rng(uint64_t seed, uint64_t stream) : gen_(SplitMix64(seed * 1000003ULL + stream)) {}
  double Gauss() { return normal_(gen_); }
  double Uniform(double a = 0.0, double b = 1.0) { return a + (b - a) * uniform_(gen_); }

 private:
  std::mt19937_64 gen_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
};

// First-order Gauss-Markov error: stationary sigma, correlation time tau.
class GaussMarkov {
 public:
  GaussMarkov(double sigma, double tau, double dt, Rng* rng)
      : a_(std::exp(-dt / tau)), s_(sigma * std::sqrt(1.0 - a_ * a_)), rng_(rng) {
    x_ = sigma * rng_->Gauss();
  }
  double Next() {
    x_ = a_ * x_ + s_ * rng_->Gauss();
    return x_;
  }

 private:
  double a_, s_, x_ = 0.0;
  Rng* rng_;
};

// Exact first-order lag for a step of length h.
inline double LagStep(double y, double x, double h, double tau) {
  if (tau <= 0.0) return x;
  return y + (1.0 - std::exp(-h / tau)) * (x - y);
}

// Saturation vapour pressure over water (Buck 1981), Pa.
inline double SaturationVapourPressure(double t_k) {
  double c = t_k - 273.15;
  return 611.21 * std::exp((18.678 - c / 234.5) * (c / (257.14 + c)));
}
inline double MoistDensity(double p, double t_k, double rh_pct) {
  double e = rh_pct / 100.0 * SaturationVapourPressure(t_k);
  return (p - e) / (kRd * t_k) + e / (kRv * t_k);
}
// Impact pressure (total minus static) of isentropic flow, gamma 1.4: the inverse of
// |U| = sqrt(7 p / rho ((qc/p + 1)^(2/7) - 1)).
inline double ImpactPressure(double p, double rho, double speed) {
  return p * (std::pow(1.0 + rho * speed * speed / (7.0 * p), 3.5) - 1.0);
}

// Boundary-layer atmosphere: a constant lapse rate, hydrostatic pressure, humidity falling
// slowly with height.
struct Atmosphere {
  double p_ground = 97000.0;   // Pa at the ground
  double t_ground = 293.0;     // K
  double lapse = 0.0080;       // K/m (slightly super-adiabatic afternoon surface layer)
  double rh_ground = 55.0;     // %
  double rh_per_m = -0.03;     // %/m
  double T(double h) const { return t_ground - lapse * h; }
  double P(double h) const {
    return p_ground * std::pow(T(h) / t_ground, kG / (kRd * lapse));
  }
  double RH(double h) const { return rh_ground + rh_per_m * h; }
  double Rho(double h) const { return MoistDensity(P(h), T(h), RH(h)); }
};

// WGS-84 local tangent plane -> geodetic (adequate over a few km).
struct Geodesy {
  double lat0_deg = 0.0, lon0_deg = 0.0;
  double ground_msl = 0.0;  // m
  double geoid_n = 0.0;     // geoid undulation, m (ellipsoidal = MSL + N)
  void ToLatLon(double north, double east, double* lat, double* lon) const {
    constexpr double a = 6378137.0, e2 = 6.69437999014e-3;
    double s = std::sin(lat0_deg * kDeg);
    double w = std::sqrt(1.0 - e2 * s * s);
    double rm = a * (1.0 - e2) / (w * w * w), rn = a / w;
    *lat = lat0_deg + north / rm / kDeg;
    *lon = lon0_deg + east / (rn * std::cos(lat0_deg * kDeg)) / kDeg;
  }
};

// Civil date <-> days since 1970-01-01 (proleptic Gregorian).
inline int64_t DaysFromCivil(int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const int64_t era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<int64_t>(doe) - 719468;
}
struct Civil {
  int year;
  unsigned month, day, hour, minute, second;
};
inline Civil CivilFromUnix(int64_t unix_s) {
  int64_t z = (unix_s >= 0 ? unix_s : unix_s - 86399) / 86400;
  int64_t sod = unix_s - z * 86400;
  z += 719468;
  const int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const unsigned doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  const unsigned d = doy - (153 * mp + 2) / 5 + 1;
  const unsigned m = mp + (mp < 10 ? 3 : -9);
  Civil c{};
  c.year = static_cast<int>(yoe + era * 400 + (m <= 2));
  c.month = m;
  c.day = d;
  c.hour = static_cast<unsigned>(sod / 3600);
  c.minute = static_cast<unsigned>(sod % 3600 / 60);
  c.second = static_cast<unsigned>(sod % 60);
  return c;
}
// GPS - UTC leap seconds for dates from 2012-07-01 on.
inline int LeapSeconds(int64_t unix_s) {
  if (unix_s >= 1483228800) return 18;  // 2017-01-01
  if (unix_s >= 1435708800) return 17;  // 2015-07-01
  return 16;
}
constexpr int64_t kGpsEpochUnix = 315964800;  // 1980-01-06T00:00:00Z

// Shortest round-trip decimal form of a double.
inline std::string Shortest(double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v + 0.0);  // + 0.0: no "-0"
  return std::string(buf, r.ptr);
}

}  // namespace indep
