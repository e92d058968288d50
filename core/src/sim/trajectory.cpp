#include "trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "probecal/core/units.hpp"

namespace probecal::sim::detail {

namespace {
constexpr double kPi = std::numbers::pi;
}

GroundTrack::GroundTrack(const TrajectoryOptions& o)
    : racetrack_(o.kind == TrajectoryKind::kRacetrack),
      sign_(o.turn == TurnDirection::kClockwise ? 1.0 : -1.0),
      radius_(o.radius_m) {
  if (!racetrack_) {
    const double bearing = units::DegToRad(o.start_bearing_deg);
    track0_ = bearing + sign_ * 0.5 * kPi;
    start_ = radius_ * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
    return;
  }
  track0_ = units::DegToRad(o.leg_heading_deg);
  leg_ = o.leg_length_m;
  ramp_ = o.curvature_ramp_m;
  turn_length_ = kPi * radius_ + ramp_;
  lap_ = 2.0 * (leg_ + turn_length_);
  // Displacement over the first leg and turn (midpoint rule); the figure is centrally symmetric
  // about the start + half of it, which is put on the centre.
  constexpr int kSteps = 20000;
  const double length = leg_ + turn_length_;
  Eigen::Vector2d d = Eigen::Vector2d::Zero();
  for (int i = 0; i < kSteps; ++i) {
    const double chi = Track((i + 0.5) * length / kSteps);
    d += length / kSteps * Eigen::Vector2d(std::cos(chi), std::sin(chi));
  }
  start_ = -0.5 * d;
}

double GroundTrack::TurnAngle(double u) const {
  const double r = radius_, lr = ramp_, lc = kPi * radius_ - ramp_;
  if (u < lr) return (u / 2.0 - lr / (2.0 * kPi) * std::sin(kPi * u / lr)) / r;
  if (u < lr + lc) return lr / (2.0 * r) + (u - lr) / r;
  const double v = std::min(u - lr - lc, lr);
  return lr / (2.0 * r) + lc / r + (v / 2.0 + lr / (2.0 * kPi) * std::sin(kPi * v / lr)) / r;
}

double GroundTrack::Track(double sigma) const {
  if (!racetrack_) return track0_ + sign_ * sigma / radius_;
  const double laps = std::floor(sigma / lap_);
  const double s = sigma - laps * lap_;
  double turned = laps * 2.0 * kPi;
  if (s < leg_) {
    // first leg
  } else if (s < leg_ + turn_length_) {
    turned += TurnAngle(s - leg_);
  } else if (s < 2.0 * leg_ + turn_length_) {
    turned += kPi;
  } else {
    turned += kPi + TurnAngle(s - 2.0 * leg_ - turn_length_);
  }
  return track0_ + sign_ * turned;
}

HeightSchedule::HeightSchedule(const TrajectoryOptions& o, double duration_s) {
  std::vector<AltitudeLevel> levels;
  switch (o.kind) {
    case TrajectoryKind::kOrbit:
    case TrajectoryKind::kRacetrack:
      levels.push_back({o.altitude_agl_m, 0.0});
      break;
    case TrajectoryKind::kSpiral: {
      const double leg = (o.spiral_top_agl_m - o.spiral_bottom_agl_m) / o.climb_rate_mps;
      const auto legs = static_cast<std::size_t>(std::ceil(duration_s / leg)) + 2;
      for (std::size_t i = 0; i <= legs; ++i) {
        levels.push_back({i % 2 == 0 ? o.spiral_bottom_agl_m : o.spiral_top_agl_m, 0.0});
      }
      break;
    }
    case TrajectoryKind::kSteppedOrbits:
      levels = o.levels;
      break;
  }
  double t = 0.0;
  for (std::size_t i = 0; i < levels.size(); ++i) {
    if (levels[i].dwell_s > 0.0 || i + 1 == levels.size()) {
      const double dwell = i + 1 == levels.size() ? 1e12 : levels[i].dwell_s;
      segments_.push_back({t, dwell, levels[i].altitude_agl_m, 0.0, 0.0, 0.0});
      t += dwell;
    }
    if (i + 1 == levels.size()) break;
    const double dz = levels[i + 1].altitude_agl_m - levels[i].altitude_agl_m;
    if (dz == 0.0) continue;
    double ramp = o.climb_ramp_s, rate = o.climb_rate_mps;
    if (std::abs(dz) < rate * ramp) rate = std::abs(dz) / ramp;  // no constant-rate part
    const double duration = std::abs(dz) / rate + ramp;
    segments_.push_back({t, duration, levels[i].altitude_agl_m, dz, ramp, std::copysign(rate, dz)});
    t += duration;
  }
}

const HeightSchedule::Segment& HeightSchedule::Find(double t_s) const {
  auto it = std::upper_bound(segments_.begin(), segments_.end(), t_s,
                             [](double t, const Segment& s) { return t < s.t0; });
  if (it == segments_.begin()) return segments_.front();
  return *(it - 1);
}

double HeightSchedule::Height(double t_s) const {
  const Segment& s = Find(t_s);
  if (s.rate == 0.0) return s.z0;
  const double tau = std::clamp(t_s - s.t0, 0.0, s.duration);
  const double tr = s.ramp;
  if (tau < tr) return s.z0 + s.rate * (tau / 2.0 - tr / (2.0 * kPi) * std::sin(kPi * tau / tr));
  if (tau < s.duration - tr) return s.z0 + s.rate * (tr / 2.0 + (tau - tr));
  const double v = tau - (s.duration - tr);
  return s.z0 + s.rate * (tr / 2.0 + (s.duration - 2.0 * tr) + v / 2.0 +
                          tr / (2.0 * kPi) * std::sin(kPi * v / tr));
}

double HeightSchedule::ClimbRate(double t_s) const {
  const Segment& s = Find(t_s);
  if (s.rate == 0.0) return 0.0;
  const double tau = t_s - s.t0;
  if (tau <= 0.0 || tau >= s.duration) return 0.0;
  const double tr = s.ramp;
  if (tau < tr) return s.rate * 0.5 * (1.0 - std::cos(kPi * tau / tr));
  if (tau < s.duration - tr) return s.rate;
  return s.rate * 0.5 * (1.0 + std::cos(kPi * (tau - (s.duration - tr)) / tr));
}

}  // namespace probecal::sim::detail
