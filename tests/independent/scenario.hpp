// SPDX-License-Identifier: GPL-3.0-or-later
// Command-line options, injected biases, and the flight plan of each scenario: path geometry
// (orbit, stepped orbits, racetrack), the height and airspeed schedules, site, atmosphere and wind.
#pragma once

#include <string>
#include <vector>

#include "common.hpp"

namespace indep {

enum class ScenarioKind { kOrbitLaminar, kOrbitTurbulent, kSteppedTurbulent, kRacetrackLaminar };

struct Options {
  std::string out_dir;
  ScenarioKind kind = ScenarioKind::kOrbitLaminar;
  std::string scenario_name = "orbit-laminar";
  uint64_t seed = 1;
  double duration = -1.0;  // < 0: the scenario's default
  double reference_lag = 0.0;
  std::string biases = "none";
  bool ins_gps_time = true;
  bool noise = true;
  double gps_latency_max = 0.004;
  double daq_drift_ppm = 0.0;
  double tubing_lag = 0.0;
};

// Paper 000 Eqs. 7-11: true = logged + delta for the angles, Q = zeta Q_m, and the probe sample
// stamped t + dt holds the flow of time t.
struct Biases {
  double dtheta_deg = 0.0, dphi_deg = 0.0, dgamma_deg = 0.0, zeta = 1.0, dt_s = 0.0;
};
Biases BiasesByName(const std::string& name);

struct TurbulenceParams {
  bool enabled = false;
  double sigma_u = 0.5, sigma_v = 0.5, sigma_w = 0.5;  // m/s
  double length_uv = 100.0;                            // m
  double length_w_max = 100.0;                         // m; L_w = min(h, this), at least 20 m
  double uw_noise_correlation = -0.5;                  // drives a negative u'w' covariance
};

struct MeanWind {
  double speed_ref = 5.0;     // m/s at h_ref
  double from_deg_ref = 0.0;  // meteorological direction at h_ref
  double h_ref = 50.0;
  double shear_exponent = 0.14;
  double veer_deg_per_m = 0.05;
  Vec3 At(double h_agl) const;  // NED, the velocity of the air
};

struct Scenario {
  ScenarioKind kind{};
  double duration = 300.0;
  double warmup = 60.0;  // flown before the record starts (captures the path, settles the loops)
  // Path: orbit around the origin, or a racetrack (stadium) centred on it.
  bool racetrack = false;
  double radius = 90.0;
  int direction = 1;            // +1 clockwise seen from above, -1 anticlockwise
  double track_axis_rad = 0.0;  // racetrack: course of its long axis
  double leg_length = 1000.0;
  double orbit_start_angle = 0.0;
  // Schedules.
  std::vector<double> speed_times, speed_values;  // step start times and new targets
  double speed_transition = 6.0;
  std::vector<double> level_heights;  // stepped: heights; others: one
  double level_duration = 0.0;
  double climb_rate = 2.0, climb_ramp = 5.0;
  // Environment.
  Atmosphere atmo;
  MeanWind wind;
  TurbulenceParams turb;
  Geodesy geo;
  int64_t start_unix_ns = 0;

  double AirspeedCmd(double t) const;
  void HeightCmd(double t, double* h, double* hdot) const;
};

Scenario MakeScenario(const Options& opt);

// Lateral guidance: desired ground course and the path-curvature feed-forward acceleration
// (positive: turn right) for the aircraft at (north, east) with ground velocity (vn, ve).
struct GuidanceCmd {
  double course = 0.0;
  double accel_ff = 0.0;
};
GuidanceCmd Guide(const Scenario& s, double north, double east, double vn, double ve);

}  // namespace indep
