#include "airframe.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "probecal/core/units.hpp"

namespace probecal::sim::detail {
namespace {

constexpr double kRateStep = 1e-3;     // s, central difference of the attitude
constexpr double kHeadingStep = 1e-3;  // s, central difference of the planned heading

double WrapPi(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

}  // namespace

Eigen::Matrix3d BodyToNed(double yaw, double pitch, double roll) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Airframe::Airframe(const FlightSimulationOptions& options, const WindField& field)
    : field_(field),
      track_(options.trajectory),
      schedule_(options.trajectory, options.duration_s),
      trajectory_(options.trajectory),
      alpha_trim_(units::DegToRad(options.aircraft.trim_alpha_deg)) {}

WindTriangle Airframe::Solve(double sigma, double t, const Eigen::Vector3d& wind) const {
  const double chi = track_.Track(sigma);
  const Eigen::Vector2d along(std::cos(chi), std::sin(chi));
  const double climb = schedule_.ClimbRate(t);
  const double airspeed = trajectory_.AirspeedAt(t);
  // Vertical: V_g,d = -climb, so V_a,d = -climb - W_d.
  const double va_d = std::clamp(-climb - wind.z(), -0.9 * airspeed, 0.9 * airspeed);
  const double va_h = std::sqrt(airspeed * airspeed - va_d * va_d);
  const Eigen::Vector2d w_h(wind.x(), wind.y());
  const double w_along = along.dot(w_h);
  const double w_cross = along.x() * w_h.y() - along.y() * w_h.x();
  const double s = w_along + std::sqrt(std::max(0.0, va_h * va_h - w_cross * w_cross));
  WindTriangle out;
  const Eigen::Vector2d va_2 = s * along - w_h;
  out.air_velocity = Eigen::Vector3d(va_2.x(), va_2.y(), va_d);
  out.ground_velocity = Eigen::Vector3d(s * along.x(), s * along.y(), -climb);
  out.ground_speed = s;
  return out;
}

double Airframe::PlannedHeading(double sigma, double t) const {
  const Eigen::Vector3d va = Solve(sigma, t, field_.Mean(schedule_.Height(t))).air_velocity;
  return std::atan2(va.y(), va.x());
}

Attitude Airframe::AttitudeAt(double sigma, double t, const Eigen::Vector3d& wind_f) const {
  const WindTriangle tri = Solve(sigma, t, wind_f);
  const double s = tri.ground_speed;
  const double h = kHeadingStep;
  const double heading_rate =
      WrapPi(PlannedHeading(sigma + h * s, t + h) - PlannedHeading(sigma - h * s, t - h)) /
      (2.0 * h);
  const double roll = std::atan(trajectory_.AirspeedAt(t) * heading_rate / kGravity);
  // Yaw and pitch that put V_a at [cos a, 0, sin a] V in body axes (zero sideslip).
  const Eigen::Vector3d& va = tri.air_velocity;
  const double gamma = std::asin(std::clamp(-va.z() / va.norm(), -1.0, 1.0));
  const double chi = std::atan2(va.y(), va.x());
  const double a = std::cos(alpha_trim_);
  const double b = std::sin(alpha_trim_) * std::cos(roll);
  const double pitch = std::atan2(b, a) + std::asin(std::sin(gamma) / std::hypot(a, b));
  const double h1 = std::cos(alpha_trim_) * std::cos(pitch) +
                    std::sin(alpha_trim_) * std::cos(roll) * std::sin(pitch);
  const double h2 = -std::sin(alpha_trim_) * std::sin(roll);
  Attitude out;
  out.yaw = WrapPi(chi - std::atan2(h2, h1));
  out.pitch = pitch;
  out.roll = roll;
  out.body_to_ned = BodyToNed(out.yaw, out.pitch, out.roll);
  return out;
}

Eigen::Vector3d Airframe::BodyRates(double sigma, double t, const Eigen::Vector3d& wind_f,
                                    const Eigen::Vector3d& wind_f_rate) const {
  const double h = kRateStep;
  const double s = Solve(sigma, t, wind_f).ground_speed;
  const Eigen::Matrix3d before =
      AttitudeAt(sigma - h * s, t - h, wind_f - h * wind_f_rate).body_to_ned;
  const Eigen::Matrix3d after =
      AttitudeAt(sigma + h * s, t + h, wind_f + h * wind_f_rate).body_to_ned;
  const Eigen::AngleAxisd delta(before.transpose() * after);
  return delta.axis() * delta.angle() / (2.0 * h);
}

}  // namespace probecal::sim::detail
