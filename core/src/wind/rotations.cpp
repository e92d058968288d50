#include "probecal/core/wind/rotations.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "../signal/text.hpp"
#include "probecal/core/signal/resample.hpp"

namespace probecal::wind {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Derivative at i of the series y(t) by the three-point (parabola) formula, one-sided at ends.
double Derivative(std::span<const double> t, const std::vector<double>& y, std::size_t i) {
  const std::size_t n = t.size();
  if (n < 2) return kNaN;
  if (i == 0) return (y[1] - y[0]) / (t[1] - t[0]);
  if (i == n - 1) return (y[n - 1] - y[n - 2]) / (t[n - 1] - t[n - 2]);
  const double h0 = t[i] - t[i - 1], h1 = t[i + 1] - t[i];
  const double s0 = (y[i] - y[i - 1]) / h0, s1 = (y[i + 1] - y[i]) / h1;
  return (h1 * s0 + h0 * s1) / (h0 + h1);
}

}  // namespace

Eigen::Matrix3d BodyToNed(double yaw, double pitch, double roll) {
  const double cp = std::cos(yaw), sp = std::sin(yaw);
  const double ct = std::cos(pitch), st = std::sin(pitch);
  const double cf = std::cos(roll), sf = std::sin(roll);
  // Rows of L_BI (paper 001 Eq. 7, C12 = cos(theta) sin(psi)); L_IB is its transpose.
  Eigen::Matrix3d l_bi;
  l_bi << ct * cp, ct * sp, -st,                                //
      sf * st * cp - cf * sp, sf * st * sp + cf * cp, sf * ct,  //
      cf * st * cp + sf * sp, cf * st * sp - sf * cp, cf * ct;
  return l_bi.transpose();
}

Eigen::Matrix3d ProbeToBody(const ProbeMounting& m) {
  return BodyToNed(m.yaw_deg * kDegToRad, m.pitch_deg * kDegToRad, m.roll_deg * kDegToRad);
}

Eigen::Vector3d BodyRatesFromEuler(double pitch, double roll, double yaw_rate, double pitch_rate,
                                   double roll_rate) {
  const double ct = std::cos(pitch), st = std::sin(pitch);
  const double cf = std::cos(roll), sf = std::sin(roll);
  return {roll_rate - yaw_rate * st, pitch_rate * cf + yaw_rate * ct * sf,
          -pitch_rate * sf + yaw_rate * ct * cf};
}

Status BodyRatesFromEulerSeries(std::span<const double> t, std::span<const double> yaw_deg,
                                std::span<const double> pitch_deg, std::span<const double> roll_deg,
                                std::vector<double>& p, std::vector<double>& q,
                                std::vector<double>& r) {
  const std::size_t n = t.size();
  if (yaw_deg.size() != n || pitch_deg.size() != n || roll_deg.size() != n) {
    return MakeError(
        ErrorCode::kInvalidArgument,
        signal::detail::Str("body rates: ", n, " times but ", yaw_deg.size(), "/", pitch_deg.size(),
                            "/", roll_deg.size(), " yaw/pitch/roll samples"));
  }
  if (n < 2) {
    return MakeError(ErrorCode::kInvalidArgument, "body rates: need at least two samples");
  }
  if (auto s = signal::CheckIncreasingTimes(t, "time_s"); !s) return s;
  std::vector<double> yaw(n), pitch(n), roll(n);
  for (std::size_t i = 0; i < n; ++i) {
    yaw[i] = yaw_deg[i];
    roll[i] = roll_deg[i];
  }
  signal::UnwrapDegrees(yaw);
  signal::UnwrapDegrees(roll);
  for (std::size_t i = 0; i < n; ++i) {
    yaw[i] *= kDegToRad;
    roll[i] *= kDegToRad;
    pitch[i] = pitch_deg[i] * kDegToRad;
  }
  p.resize(n);
  q.resize(n);
  r.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d w = BodyRatesFromEuler(pitch[i], roll[i], Derivative(t, yaw, i),
                                                 Derivative(t, pitch, i), Derivative(t, roll, i));
    p[i] = w.x();
    q[i] = w.y();
    r[i] = w.z();
  }
  return {};
}

}  // namespace probecal::wind
