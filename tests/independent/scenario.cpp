// SPDX-License-Identifier: GPL-3.0-or-later
#include "scenario.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace indep {

Biases BiasesByName(const std::string& name) {
  if (name == "none") return {};
  if (name == "paper000") return {-6.4, 0.9, 2.1, 1.07, -0.045};
  if (name == "table1") return {-3.9, 0.78, 1.3, 1.15, 2.6};
  throw std::invalid_argument("--biases must be none, paper000 or table1, not '" + name + "'");
}

Vec3 MeanWind::At(double h_agl) const {
  double h = std::max(h_agl, 2.0);
  double speed = speed_ref * std::pow(h / h_ref, shear_exponent);
  double from = (from_deg_ref + veer_deg_per_m * (h - h_ref)) * kDeg;
  return {-speed * std::cos(from), -speed * std::sin(from), 0.0};
}

namespace {
double SmoothStep(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return 0.5 - 0.5 * std::cos(kPi * s);
}
// Climb of dh at a peak rate with raised-cosine ramps of length tr: height and rate at tau.
void ClimbProfile(double tau, double dh, double rate, double tr, double* h, double* hdot) {
  double tp = std::abs(dh) / rate - tr;  // plateau
  double sgn = dh >= 0 ? 1.0 : -1.0;
  double total = 2.0 * tr + tp;
  tau = std::clamp(tau, 0.0, total);
  double ramp_h = rate * tr / 2.0;
  double x, v;
  if (tau < tr) {
    v = rate * SmoothStep(tau / tr);
    x = rate * (tau / 2.0 - tr / (2.0 * kPi) * std::sin(kPi * tau / tr));
  } else if (tau < tr + tp) {
    v = rate;
    x = ramp_h + rate * (tau - tr);
  } else {
    double u = tau - tr - tp;
    v = rate * (1.0 - SmoothStep(u / tr));
    x = ramp_h + rate * tp + rate * (u / 2.0 + tr / (2.0 * kPi) * std::sin(kPi * u / tr));
  }
  *h = sgn * x;
  *hdot = sgn * v;
}
}  // namespace

double Scenario::AirspeedCmd(double t) const {
  double v = speed_values.empty() ? 18.0 : speed_values.front();
  for (size_t i = 1; i < speed_values.size(); ++i) {
    double s = (t - speed_times[i]) / speed_transition;
    if (s <= 0) break;
    v = speed_values[i - 1] + (speed_values[i] - speed_values[i - 1]) * SmoothStep(s);
  }
  return v;
}

void Scenario::HeightCmd(double t, double* h, double* hdot) const {
  *h = level_heights.front();
  *hdot = 0.0;
  if (level_heights.size() < 2 || t < level_duration) return;
  double t0 = level_duration;
  for (size_t i = 1; i < level_heights.size(); ++i) {
    double dh = level_heights[i] - level_heights[i - 1];
    double climb_time = std::abs(dh) / climb_rate + climb_ramp;
    if (t < t0 + climb_time) {
      double x, v;
      ClimbProfile(t - t0, dh, climb_rate, climb_ramp, &x, &v);
      *h = level_heights[i - 1] + x;
      *hdot = v;
      return;
    }
    *h = level_heights[i];
    t0 += climb_time + level_duration;
    if (t < t0) return;
  }
}

Scenario MakeScenario(const Options& opt) {
  Scenario s;
  s.kind = opt.kind;
  Rng rng(opt.seed, 1);
  // Site: near the ARM Southern Great Plains facility (Oklahoma), EGM96 undulation about -27 m.
  s.geo.lat0_deg = 36.605 + rng.Uniform(-0.02, 0.02);
  s.geo.lon0_deg = -97.485 + rng.Uniform(-0.02, 0.02);
  s.geo.ground_msl = 315.0 + rng.Uniform(-5.0, 5.0);
  s.geo.geoid_n = -27.3;
  // Start: a day between 2016-03-01 and 2024-10-31, 14:00-22:00 UTC, at a whole millisecond.
  int64_t day0 = DaysFromCivil(2016, 3, 1), day1 = DaysFromCivil(2024, 10, 31);
  int64_t day = day0 + static_cast<int64_t>(rng.Uniform(0.0, 1.0) * static_cast<double>(day1 - day0));
  int64_t ms = static_cast<int64_t>(rng.Uniform(14.0 * 3600e3, 22.0 * 3600e3));
  s.start_unix_ns = (day * 86400LL * 1000LL + ms) * 1000000LL;
  // Atmosphere.
  s.atmo.t_ground = 288.0 + rng.Uniform(0.0, 15.0);
  s.atmo.rh_ground = rng.Uniform(35.0, 75.0);
  double p_msl = rng.Uniform(100600.0, 102200.0);
  s.atmo.p_ground = p_msl * std::pow(1.0 - 0.0065 * s.geo.ground_msl / (s.atmo.t_ground + 0.0065 * s.geo.ground_msl), 5.2559);
  // Mean wind at 50 m: 4-6 m/s from a seed-dependent direction, power-law shear and veer.
  s.wind.speed_ref = rng.Uniform(4.0, 6.0);
  s.wind.from_deg_ref = rng.Uniform(0.0, 360.0);
  s.direction = rng.Uniform() < 0.5 ? 1 : -1;
  s.radius = rng.Uniform(80.0, 100.0);
  s.orbit_start_angle = rng.Uniform(-kPi, kPi);
  s.track_axis_rad = rng.Uniform(-kPi, kPi);

  switch (opt.kind) {
    case ScenarioKind::kOrbitLaminar:
    case ScenarioKind::kOrbitTurbulent:
      s.duration = 300.0;
      s.level_heights = {50.0};
      break;
    case ScenarioKind::kSteppedTurbulent:
      s.duration = 620.0;
      s.level_heights = {40.0, 100.0, 160.0};
      break;
    case ScenarioKind::kRacetrackLaminar:
      s.duration = 500.0;
      s.racetrack = true;
      s.radius = 100.0;
      s.level_heights = {80.0};
      break;
  }
  if (opt.duration > 0) s.duration = opt.duration;
  s.turb.enabled = opt.kind == ScenarioKind::kOrbitTurbulent || opt.kind == ScenarioKind::kSteppedTurbulent;
  s.turb.length_uv = rng.Uniform(90.0, 110.0);
  if (s.level_heights.size() > 1) {
    double climbs = 0;
    for (size_t i = 1; i < s.level_heights.size(); ++i)
      climbs += std::abs(s.level_heights[i] - s.level_heights[i - 1]) / s.climb_rate + s.climb_ramp;
    s.level_duration = (s.duration - climbs) / static_cast<double>(s.level_heights.size());
  }
  // Airspeed: steps of 2-3 m/s every 60-100 s (not in the stepped flight); the first target
  // holds during the warm-up.
  s.speed_times.push_back(-1e9);
  s.speed_values.push_back(18.0);
  if (opt.kind != ScenarioKind::kSteppedTurbulent) {
    double t = rng.Uniform(25.0, 45.0);
    double v = 18.0;
    while (t < s.duration) {
      double step = rng.Uniform(2.0, 3.0);
      double up = v + step <= 21.5, down = v - step >= 15.5;
      v += (up && (!down || rng.Uniform() < 0.5)) ? step : -step;
      s.speed_times.push_back(t);
      s.speed_values.push_back(v);
      t += rng.Uniform(60.0, 100.0);
    }
  }
  return s;
}

namespace {
GuidanceCmd CircleGuide(double cn, double ce, double radius, int dir, double north, double east, double vg) {
  double rn = north - cn, re = east - ce;
  double d = std::hypot(rn, re);
  double eta = std::atan2(re, rn);
  constexpr double kRadialGain = 1.0 / 40.0;  // 1/m
  GuidanceCmd g;
  g.course = eta + dir * (kPi / 2.0 + std::atan(kRadialGain * (d - radius)));
  g.accel_ff = dir * vg * vg / radius;
  return g;
}
GuidanceCmd LineGuide(double pn, double pe, double course, double north, double east) {
  double e = -(north - pn) * std::sin(course) + (east - pe) * std::cos(course);  // right of line
  constexpr double kCrossGain = 1.0 / 40.0;
  return {course - std::atan(kCrossGain * e), 0.0};
}
}  // namespace

GuidanceCmd RacetrackGuide(const Scenario& s, double north, double east, double vg);

GuidanceCmd Guide(const Scenario& s, double north, double east, double vn, double ve) {
  double vg = std::hypot(vn, ve);
  if (!s.racetrack) return CircleGuide(0.0, 0.0, s.radius, s.direction, north, east, vg);
  // Like an L1 controller, anticipate the segment changes: the curvature feed-forward is the
  // mean over the next 2 s of the track.
  GuidanceCmd g = RacetrackGuide(s, north, east, vg);
  double ff = 0.0;
  const int n = 5;
  for (int i = 0; i < n; ++i) {
    double ahead = 2.0 * i / (n - 1);
    ff += RacetrackGuide(s, north + vn * ahead, east + ve * ahead, vg).accel_ff / n;
  }
  g.accel_ff = ff;
  return g;
}

GuidanceCmd RacetrackGuide(const Scenario& s, double north, double east, double vg) {
  double ax = std::cos(s.track_axis_rad), ay = std::sin(s.track_axis_rad);  // axis (N, E)
  double nx = -ay, ny = ax;                                                 // right normal
  double xa = north * ax + east * ay, ya = north * nx + east * ny;
  double half = s.leg_length / 2.0;
  int dir = s.direction;
  if (xa > half) return CircleGuide(half * ax, half * ay, s.radius, dir, north, east, vg);
  if (xa < -half) return CircleGuide(-half * ax, -half * ay, s.radius, dir, north, east, vg);
  if (ya * dir < 0)  // leg flown along +axis
    return LineGuide(-dir * s.radius * nx, -dir * s.radius * ny, s.track_axis_rad, north, east);
  return LineGuide(dir * s.radius * nx, dir * s.radius * ny, s.track_axis_rad + kPi, north, east);
}

}  // namespace indep
