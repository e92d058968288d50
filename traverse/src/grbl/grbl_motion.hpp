// Motion profiles of the simulated Grbl (private to traverse/src/grbl): the trapezoid of one
// straight-line block that starts and ends at rest, and the deceleration of a feed hold.
#pragma once

#include <algorithm>
#include <cmath>

namespace probecal::traverse::grbl {

// Path length s(t) of a block of `length` from rest to rest: accelerate at `accel` to at most
// `v_max`, cruise, decelerate. Triangular when the block is too short to reach v_max.
struct Trapezoid {
  double length = 0.0;
  double v_peak = 0.0;
  double accel = 1.0;
  double t_acc = 0.0;
  double t_cruise = 0.0;
  double d_acc = 0.0;

  static Trapezoid Make(double length, double v_max, double accel) {
    Trapezoid p;
    p.length = std::max(length, 0.0);
    p.accel = accel;
    p.v_peak = std::min(v_max, std::sqrt(accel * p.length));
    p.t_acc = p.v_peak / accel;
    p.d_acc = 0.5 * p.v_peak * p.t_acc;
    p.t_cruise = p.v_peak > 0.0 ? (p.length - 2.0 * p.d_acc) / p.v_peak : 0.0;
    p.t_cruise = std::max(p.t_cruise, 0.0);
    return p;
  }
  [[nodiscard]] double Duration() const { return 2.0 * t_acc + t_cruise; }
  [[nodiscard]] double S(double t) const {
    if (t <= 0.0) return 0.0;
    if (t < t_acc) return 0.5 * accel * t * t;
    if (t < t_acc + t_cruise) return d_acc + v_peak * (t - t_acc);
    const double r = Duration() - t;
    if (r <= 0.0) return length;
    return length - 0.5 * accel * r * r;
  }
  [[nodiscard]] double V(double t) const {
    if (t <= 0.0 || t >= Duration()) return 0.0;
    if (t < t_acc) return accel * t;
    if (t < t_acc + t_cruise) return v_peak;
    return accel * (Duration() - t);
  }
  // Time at which the path reaches s (0 <= s <= length).
  [[nodiscard]] double TimeAt(double s) const {
    s = std::clamp(s, 0.0, length);
    if (s < d_acc) return std::sqrt(2.0 * s / accel);
    if (s <= length - d_acc && v_peak > 0.0) return t_acc + (s - d_acc) / v_peak;
    return Duration() - std::sqrt(std::max(0.0, 2.0 * (length - s) / accel));
  }
};

// Deceleration from speed v0 at `accel` until rest (a feed hold).
struct Deceleration {
  double v0 = 0.0;
  double accel = 1.0;
  [[nodiscard]] double Duration() const { return v0 / accel; }
  [[nodiscard]] double Distance() const { return 0.5 * v0 * v0 / accel; }
  [[nodiscard]] double S(double t) const {
    t = std::clamp(t, 0.0, Duration());
    return v0 * t - 0.5 * accel * t * t;
  }
  [[nodiscard]] double V(double t) const { return std::max(0.0, v0 - accel * std::max(t, 0.0)); }
  [[nodiscard]] double TimeAt(double s) const {
    s = std::clamp(s, 0.0, Distance());
    return (v0 - std::sqrt(std::max(0.0, v0 * v0 - 2.0 * accel * s))) / accel;
  }
};

}  // namespace probecal::traverse::grbl
