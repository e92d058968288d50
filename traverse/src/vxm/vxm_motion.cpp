// Trapezoidal motion profile (see vxm_motion.hpp).
#include "probecal/traverse/vxm_motion.hpp"

#include <algorithm>
#include <cmath>

namespace probecal::traverse::vxm {

MotionProfile::MotionProfile(double u0, double speed, double accel, double distance)
    : u0_(std::max(u0, 0.0)), accel_(accel), decel_(accel), distance_(std::max(distance, 0.0)) {
  const double v = std::max(speed, u0_);
  if (std::isinf(distance_)) {
    peak_ = v;
    t1_ = (peak_ - u0_) / accel_;
    d1_ = (peak_ * peak_ - u0_ * u0_) / (2.0 * accel_);
    tc_ = kInfinite;
    dc_ = kInfinite;
    return;
  }
  const double d_up = (v * v - u0_ * u0_) / (2.0 * accel_);
  const double d_down = v * v / (2.0 * accel_);
  peak_ = d_up + d_down <= distance_
              ? v
              : std::max(u0_, std::sqrt((2.0 * accel_ * distance_ + u0_ * u0_) / 2.0));
  t1_ = (peak_ - u0_) / accel_;
  d1_ = (peak_ * peak_ - u0_ * u0_) / (2.0 * accel_);
  double d3 = peak_ * peak_ / (2.0 * accel_);
  if (d1_ + d3 > distance_) {  // only when already too fast to stop at accel_: brake harder
    d3 = distance_ - d1_;
    decel_ = d3 > 0.0 ? peak_ * peak_ / (2.0 * d3) : accel_;
  }
  dc_ = std::max(0.0, distance_ - d1_ - d3);
  tc_ = peak_ > 0.0 ? dc_ / peak_ : 0.0;
  t3_ = peak_ / decel_;
}

double MotionProfile::Duration() const {
  return std::isinf(distance_) ? kInfinite : t1_ + tc_ + t3_;
}

double MotionProfile::DistanceAt(double t) const {
  if (t <= 0.0) return 0.0;
  if (t <= t1_) return u0_ * t + 0.5 * accel_ * t * t;
  if (t <= t1_ + tc_) return d1_ + peak_ * (t - t1_);
  const double total = Duration();
  if (t >= total) return distance_;
  const double left = total - t;
  return std::clamp(distance_ - 0.5 * decel_ * left * left, 0.0, distance_);
}

double MotionProfile::SpeedAt(double t) const {
  if (t <= 0.0) return u0_;
  if (t <= t1_) return u0_ + accel_ * t;
  if (t <= t1_ + tc_) return peak_;
  return std::max(0.0, decel_ * (Duration() - t));
}

double MotionProfile::TimeAt(double s) const {
  if (s <= 0.0) return 0.0;
  if (s <= d1_) return (-u0_ + std::sqrt(u0_ * u0_ + 2.0 * accel_ * s)) / accel_;
  if (s <= d1_ + dc_) return t1_ + (peak_ > 0.0 ? (s - d1_) / peak_ : 0.0);
  const double left = std::max(0.0, distance_ - s);
  return Duration() - std::sqrt(2.0 * left / decel_);
}

double MotionSegment::PositionAt(Nanoseconds t) const {
  if (stalled) return frozen_at;
  if (t >= t_end) return start + direction * end_distance;
  const double s = std::min(profile.DistanceAt(ToSeconds(t - t0)), end_distance);
  return start + direction * s;
}

}  // namespace probecal::traverse::vxm
