// SPDX-License-Identifier: GPL-3.0-or-later
// The aircraft: a small fixed-wing UAS as a rigid body (6 degrees of freedom, linear aerodynamic
// derivatives), with servo and thrust dynamics and its own autopilot (airspeed by thrust,
// bank-to-turn path following with a roll-rate limit, height by pitch), integrated by RK4 at
// 1 kHz. The result is the truth history, one Sample per step.
#pragma once

#include <vector>

#include "common.hpp"
#include "probe.hpp"
#include "scenario.hpp"

namespace indep {

// Probe tip and pitot positions relative to the centre of gravity, body axes, m.
inline const Vec3 kProbeLever{0.60, 0.0, -0.05};
inline const Vec3 kPitotLever{0.25, 0.0, -0.09};

struct Sample {  // doubles only: History::At interpolates it field by field
  double t;
  double pn, pe, pd;        // CG, NED relative to the home point on the ground, m
  double vn, ve, vd;        // CG inertial velocity, NED
  double roll, pitch, yaw;  // rad (yaw continuous, not wrapped)
  double p, q, r;           // body rates, rad/s
  double wn, we, wd;        // wind at the probe tip, NED
  double alpha, beta;       // at the probe tip: tan(alpha) = w/u, tan(beta) = v/u of U_r, rad
  double tas, qdyn;         // |U_r| at the tip and 1/2 rho |U_r|^2
  double ps_tip, temp, rh, rho;
  double dp[5];             // hole pressure minus the static pressure at the tip, Pa
  double p_ref;             // absolute pressure of the transducers' reference line, Pa
  double dp_pitot;          // autopilot pitot-static differential pressure, Pa
  double p_baro;            // static pressure the autopilot barometer sees, Pa
  double roll_cmd, pitch_cmd, course_cmd;  // autopilot demands, rad
  double imet_p, imet_t, imet_rh, imet_th; // iMet sensors after their time constants
};
constexpr size_t kSampleDoubles = sizeof(Sample) / sizeof(double);

class History {
 public:
  double t0 = 0.0, step = 1e-3;
  std::vector<Sample> samples;
  Sample At(double t) const;  // linear interpolation, clamped to the ends
};

// Flies the scenario from -warmup to t_end and keeps the steps from t_keep on.
History Simulate(const Scenario& sc, const ProbeModel& probe, double t_keep, double t_end);

}  // namespace indep
