// Kinematic consistency of the synthetic flight: position vs ground velocity, body rates vs the
// attitude history, coordinated turns, trim, the trajectory shapes, and the wind equation
// (paper 001 Eq. 12 with the REFERENCE.md 0.1 corrections) closing on the truth.
#include <gtest/gtest.h>

#include <cmath>

#include "probecal/core/sim/synthetic_flight.hpp"
#include "sim_test_helpers.hpp"

namespace probecal::sim {
namespace {

using testing::kDeg;
using testing::QuietOrbit;
using testing::TruthAttitude;

constexpr double kG = 9.80665;

// Metres per degree (WGS84 radii of curvature), computed here independently of the library.
void PerDegree(double lat_deg, double& per_lat, double& per_lon) {
  const double a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2.0 - f);
  const double s = std::sin(lat_deg * kDeg);
  const double w = 1.0 - e2 * s * s;
  per_lat = a * (1.0 - e2) / std::pow(w, 1.5) * kDeg;
  per_lon = a / std::sqrt(w) * std::cos(lat_deg * kDeg) * kDeg;
}

// The wind equation, written here on its own: U = V + L_IB (omega x r) - L_IB L_BP L_BA U_r.
Eigen::Vector3d WindFromTruth(const FlightTruth& t, std::size_t i, const Eigen::Vector3d& lever,
                              const Eigen::Matrix3d& probe_to_body) {
  const Eigen::Matrix3d l_ib = TruthAttitude(t, i);
  const Eigen::Vector3d omega(t.p_rad_s[i], t.q_rad_s[i], t.r_rad_s[i]);
  const double ta = std::tan(t.alpha_deg[i] * kDeg), tb = std::tan(t.beta_deg[i] * kDeg);
  const Eigen::Vector3d ur =
      t.airspeed_mps[i] / std::sqrt(1.0 + ta * ta + tb * tb) * Eigen::Vector3d(1.0, tb, ta);
  const Eigen::Vector3d v(t.vn[i], t.ve[i], t.vd[i]);
  return v + l_ib * omega.cross(lever) - l_ib * probe_to_body * ur;
}

TEST(SimKinematics, WindEquationClosesOnTheTruth) {
  for (bool mounted : {false, true}) {
    FlightSimulationOptions o = QuietOrbit(60.0);
    o.trajectory.kind = TrajectoryKind::kSpiral;
    o.wind.turbulence.enabled = true;
    o.wind.shear = ShearProfile::kPowerLaw;
    o.wind.veer_deg_per_m = 0.1;
    o.aircraft.lever_arm_m = {0.6, 0.02, -0.05};
    if (mounted) {
      o.aircraft.probe_yaw_deg = 2.0;
      o.aircraft.probe_pitch_deg = -3.0;
      o.aircraft.probe_roll_deg = 1.0;
    }
    auto f = SimulateFlight(o);
    ASSERT_TRUE(f) << f.error().ToString();
    const FlightTruth& t = f->truth;
    const Eigen::Vector3d lever(0.6, 0.02, -0.05);
    const Eigen::Matrix3d mount = testing::BodyToNedDeg(
        o.aircraft.probe_yaw_deg, o.aircraft.probe_pitch_deg, o.aircraft.probe_roll_deg);
    double worst = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const Eigen::Vector3d u = WindFromTruth(t, i, lever, mount);
      const Eigen::Vector3d truth(t.wind_north[i], t.wind_east[i], -t.wind_up[i]);
      worst = std::max(worst, (u - truth).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst, 1e-9) << "mounted=" << mounted;
    // ...and the equation is not trivially satisfied: without the lever-arm term it fails.
    const std::size_t i = t.size() / 2;
    const Eigen::Vector3d no_lever = WindFromTruth(t, i, Eigen::Vector3d::Zero(), mount);
    const Eigen::Vector3d with = WindFromTruth(t, i, lever, mount);
    EXPECT_GT((no_lever - with).norm(), 1e-4);
  }
}

TEST(SimKinematics, PositionIsTheIntegralOfTheGroundVelocity) {
  FlightSimulationOptions o = QuietOrbit(120.0);
  o.trajectory.kind = TrajectoryKind::kSteppedOrbits;
  o.trajectory.levels = {{40.0, 20.0}, {90.0, 20.0}, {60.0, 10.0}};
  o.wind.turbulence.enabled = true;
  auto f = SimulateFlight(o);
  ASSERT_TRUE(f) << f.error().ToString();
  const FlightTruth& t = f->truth;
  double per_lat = 0.0, per_lon = 0.0;
  PerDegree(o.trajectory.centre_lat_deg, per_lat, per_lon);
  // Simpson over pairs of steps from the first sample.
  const double h = 0.005;  // s (Unix time stamps are too coarse to difference)
  double n = 0.0, e = 0.0, d = 0.0, worst = 0.0;
  for (std::size_t i = 0; i + 2 < t.size(); i += 2) {
    n += h / 3.0 * (t.vn[i] + 4.0 * t.vn[i + 1] + t.vn[i + 2]);
    e += h / 3.0 * (t.ve[i] + 4.0 * t.ve[i + 1] + t.ve[i + 2]);
    d += h / 3.0 * (t.vd[i] + 4.0 * t.vd[i + 1] + t.vd[i + 2]);
    const double dn = (t.lat_deg[i + 2] - t.lat_deg[0]) * per_lat;
    const double de = (t.lon_deg[i + 2] - t.lon_deg[0]) * per_lon;
    const double dd = -(t.alt_msl_m[i + 2] - t.alt_msl_m[0]);
    worst = std::max({worst, std::abs(dn - n), std::abs(de - e), std::abs(dd - d)});
  }
  EXPECT_LT(worst, 2e-3);  // metres after 2 minutes and ~2 km of flight
  // Ground speed of an 18 m/s aircraft in a 5 m/s wind lies within 13..23 m/s.
  for (std::size_t i = 0; i < t.size(); i += 100) {
    const double gs = std::hypot(t.vn[i], t.ve[i]);
    EXPECT_GT(gs, 11.0);
    EXPECT_LT(gs, 25.0);
  }
}

TEST(SimKinematics, BodyRatesAreTheAngularVelocityOfTheAttitudeHistory) {
  for (bool turbulent : {false, true}) {
    FlightSimulationOptions o = QuietOrbit(60.0);
    o.trajectory.kind = TrajectoryKind::kSpiral;
    o.wind.turbulence.enabled = turbulent;
    auto f = SimulateFlight(o);
    ASSERT_TRUE(f) << f.error().ToString();
    const FlightTruth& t = f->truth;
    const double h = 0.005;  // s (Unix time stamps are too coarse to difference)
    double err2 = 0.0, rate2 = 0.0, euler_err2 = 0.0;
    for (std::size_t i = 1; i + 1 < t.size(); ++i) {
      const Eigen::AngleAxisd d(TruthAttitude(t, i - 1).transpose() * TruthAttitude(t, i + 1));
      const Eigen::Vector3d fd = d.axis() * d.angle() / (2.0 * h);
      const Eigen::Vector3d w(t.p_rad_s[i], t.q_rad_s[i], t.r_rad_s[i]);
      err2 += (fd - w).squaredNorm();
      rate2 += w.squaredNorm();
      // The Euler-rate relation (REFERENCE.md 0.1): p = phi' - psi' sin(theta), ...
      const double phi = t.roll_deg[i] * kDeg, th = t.pitch_deg[i] * kDeg;
      const double dphi = (t.roll_deg[i + 1] - t.roll_deg[i - 1]) * kDeg / (2 * h);
      const double dth = (t.pitch_deg[i + 1] - t.pitch_deg[i - 1]) * kDeg / (2 * h);
      const double dpsi =
          std::remainder(t.yaw_deg[i + 1] - t.yaw_deg[i - 1], 360.0) * kDeg / (2 * h);
      const Eigen::Vector3d euler(dphi - dpsi * std::sin(th),
                                  dth * std::cos(phi) + dpsi * std::cos(th) * std::sin(phi),
                                  -dth * std::sin(phi) + dpsi * std::cos(th) * std::cos(phi));
      euler_err2 += (euler - w).squaredNorm();
    }
    const double rel = std::sqrt(err2 / rate2);
    EXPECT_LT(rel, turbulent ? 1e-2 : 1e-5) << "turbulent=" << turbulent;
    EXPECT_LT(std::sqrt(euler_err2 / rate2), turbulent ? 2e-2 : 1e-5);
    // The orbit turns: |omega| is of the order of V / R.
    EXPECT_GT(std::sqrt(rate2 / static_cast<double>(t.size())), 0.1);
  }
}

TEST(SimKinematics, CoordinatedTurnBankAndTrimWithoutWind) {
  for (TurnDirection turn : {TurnDirection::kClockwise, TurnDirection::kCounterClockwise}) {
    FlightSimulationOptions o = QuietOrbit(40.0);
    o.wind.speed_mps = 0.0;
    o.trajectory.turn = turn;
    o.aircraft.lever_arm_m = {0.0, 0.0, 0.0};
    auto f = SimulateFlight(o);
    ASSERT_TRUE(f) << f.error().ToString();
    const FlightTruth& t = f->truth;
    const double v = 18.0, r = 80.0;
    const double sign = turn == TurnDirection::kClockwise ? 1.0 : -1.0;
    const double bank = sign * std::atan(v * v / (kG * r)) / kDeg;  // 22.4 deg
    const double h = 0.005;  // s (Unix time stamps are too coarse to difference)
    for (std::size_t i = 1; i + 1 < t.size(); i += 50) {
      EXPECT_NEAR(t.roll_deg[i], bank, 1e-7);
      const double yaw_rate =
          std::remainder(t.yaw_deg[i + 1] - t.yaw_deg[i - 1], 360.0) * kDeg / (2 * h);
      EXPECT_NEAR(yaw_rate, sign * v / r, 1e-7);
      EXPECT_NEAR(t.alpha_deg[i], 3.0, 1e-9);
      EXPECT_NEAR(t.beta_deg[i], 0.0, 1e-9);
      EXPECT_NEAR(t.airspeed_mps[i], v, 1e-9);
      EXPECT_NEAR(std::hypot(t.vn[i], t.ve[i]), v, 1e-9);
    }
  }
}

TEST(SimKinematics, CoordinatedTurnInWindFollowsTheAirRelativeHeadingRate) {
  FlightSimulationOptions o = QuietOrbit(60.0);
  o.wind.speed_mps = 6.0;
  auto f = SimulateFlight(o);
  ASSERT_TRUE(f) << f.error().ToString();
  const FlightTruth& t = f->truth;
  const double h = 0.005;              // s (Unix time stamps are too coarse to difference)
  auto heading = [&](std::size_t i) {  // of V_a = V_g - W (laminar: the tip sees the mean)
    return std::atan2(t.ve[i] - t.wind_east[i], t.vn[i] - t.wind_north[i]);
  };
  double roll_min = 90.0, roll_max = -90.0;
  for (std::size_t i = 1; i + 1 < t.size(); i += 20) {
    const double rate = std::remainder(heading(i + 1) - heading(i - 1), 2 * M_PI) / (2 * h);
    EXPECT_NEAR(t.roll_deg[i], std::atan(18.0 * rate / kG) / kDeg, 2e-3);
    roll_min = std::min(roll_min, t.roll_deg[i]);
    roll_max = std::max(roll_max, t.roll_deg[i]);
  }
  EXPECT_GT(roll_max - roll_min, 3.0);  // the bank varies around the orbit in wind
}

TEST(SimKinematics, OrbitStaysOnItsCircleAndGustsMoveTheAttitude) {
  FlightSimulationOptions o = QuietOrbit(120.0);
  o.wind.turbulence.enabled = true;
  auto f = SimulateFlight(o);
  ASSERT_TRUE(f) << f.error().ToString();
  const FlightTruth& t = f->truth;
  double per_lat = 0.0, per_lon = 0.0;
  PerDegree(o.trajectory.centre_lat_deg, per_lat, per_lon);
  for (std::size_t i = 0; i < t.size(); i += 200) {
    const double n = (t.lat_deg[i] - o.trajectory.centre_lat_deg) * per_lat;
    const double e = (t.lon_deg[i] - o.trajectory.centre_lon_deg) * per_lon;
    EXPECT_NEAR(std::hypot(n, e), 80.0, 0.05);
    EXPECT_NEAR(t.height_agl_m[i], 50.0, 1e-9);
  }
  // Fast gusts reach alpha and beta; slow ones the pitch (laminar: constant pitch in the orbit).
  double alpha_var = 0.0, pitch_min = 90.0, pitch_max = -90.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    alpha_var += (t.alpha_deg[i] - 3.0) * (t.alpha_deg[i] - 3.0);
    pitch_min = std::min(pitch_min, t.pitch_deg[i]);
    pitch_max = std::max(pitch_max, t.pitch_deg[i]);
  }
  EXPECT_GT(std::sqrt(alpha_var / static_cast<double>(t.size())), 0.3);
  EXPECT_GT(pitch_max - pitch_min, 1.0);
}

TEST(SimKinematics, SteppedOrbitsDwellAtTheirLevelsAndClimbAtTheRate) {
  FlightSimulationOptions o = QuietOrbit(150.0);
  o.trajectory.kind = TrajectoryKind::kSteppedOrbits;
  o.trajectory.levels = {{20.0, 30.0}, {120.0, 30.0}, {20.0, 30.0}};
  o.trajectory.climb_rate_mps = 2.0;
  o.trajectory.climb_ramp_s = 3.0;
  auto f = SimulateFlight(o);
  ASSERT_TRUE(f) << f.error().ToString();
  const FlightTruth& t = f->truth;
  auto at = [&](double s) { return static_cast<std::size_t>(s / 0.005); };
  EXPECT_NEAR(t.height_agl_m[at(15.0)], 20.0, 1e-9);
  // Climb 100 m at 2 m/s with 3 s of ramps: 53 s, then dwell at 120 m from t = 83 s to 113 s.
  EXPECT_NEAR(t.vd[at(55.0)], -2.0, 1e-9);
  EXPECT_NEAR(t.height_agl_m[at(100.0)], 120.0, 1e-9);
  EXPECT_NEAR(t.vd[at(125.0)], 2.0, 1e-9);
  EXPECT_NEAR(t.height_agl_m[at(83.0)], 120.0, 1e-9);
}

TEST(SimKinematics, RacetrackIsCentredAndHasItsLegs) {
  FlightSimulationOptions o = QuietOrbit(0.0);
  o.wind.speed_mps = 0.0;
  o.trajectory.kind = TrajectoryKind::kRacetrack;
  o.trajectory.leg_length_m = 300.0;
  o.trajectory.leg_heading_deg = 90.0;  // legs east-west
  const double lap = 2.0 * (300.0 + M_PI * 80.0 + o.trajectory.curvature_ramp_m);
  o.duration_s = 2.0 * lap / 18.0;
  auto f = SimulateFlight(o);
  ASSERT_TRUE(f) << f.error().ToString();
  const FlightTruth& t = f->truth;
  double per_lat = 0.0, per_lon = 0.0;
  PerDegree(o.trajectory.centre_lat_deg, per_lat, per_lon);
  double mn = 0, me = 0, e_min = 1e9, e_max = -1e9;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double n = (t.lat_deg[i] - o.trajectory.centre_lat_deg) * per_lat;
    const double e = (t.lon_deg[i] - o.trajectory.centre_lon_deg) * per_lon;
    mn += n;
    me += e;
    e_min = std::min(e_min, e);
    e_max = std::max(e_max, e);
  }
  EXPECT_NEAR(mn / static_cast<double>(t.size()), 0.0, 0.5);
  EXPECT_NEAR(me / static_cast<double>(t.size()), 0.0, 0.5);
  // Along the legs: the leg plus a turn radius at each end (wider by the curvature ramps).
  EXPECT_GT(e_max - e_min, 300.0 + 2 * 80.0);
  EXPECT_LT(e_max - e_min, 300.0 + 2 * 80.0 + 2 * o.trajectory.curvature_ramp_m);
  // Straight legs fly wings level; the turns bank (no step: the curvature ramps).
  EXPECT_NEAR(t.roll_deg[static_cast<std::size_t>(5.0 / 0.005)], 0.0, 1e-9);
  double worst_step = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    worst_step = std::max(worst_step, std::abs(t.roll_deg[i] - t.roll_deg[i - 1]));
  }
  EXPECT_LT(worst_step, 0.2);
}

}  // namespace
}  // namespace probecal::sim
