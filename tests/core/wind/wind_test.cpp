// The wind equation: zero wind comes out zero for straight, banked and climbing flight with a
// lever arm and rotation rates; a headwind and a crosswind by hand; the lever-arm term by hand;
// meteorological from-directions; errors; outputs keep their capacity.
#include "probecal/core/wind/wind.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <vector>

namespace probecal::wind {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// One aircraft state, with what the probe measures in a given wind, built independently of
// wind.cpp: rotations from Eigen::AngleAxis, the probe tip's velocity from rigid-body kinematics.
struct State {
  Eigen::Vector3d ground_velocity;  // NED
  double yaw_deg, pitch_deg, roll_deg;
  Eigen::Vector3d body_rates;  // p, q, r
};

struct Series {
  std::vector<double> vn, ve, vd, yaw, pitch, roll, p, q, r, u, v, w;
  WindInputs Inputs(const Eigen::Vector3d& lever, const ProbeMounting& mounting) const {
    WindInputs in;
    in.vn = vn, in.ve = ve, in.vd = vd;
    in.yaw_deg = yaw, in.pitch_deg = pitch, in.roll_deg = roll;
    in.p_rad_s = p, in.q_rad_s = q, in.r_rad_s = r;
    in.u = u, in.v = v, in.w = w;
    in.lever_arm_m = lever;
    in.mounting = mounting;
    return in;
  }
};

Eigen::Matrix3d Rotation(double yaw_deg, double pitch_deg, double roll_deg) {
  return (Eigen::AngleAxisd(yaw_deg * kDeg, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch_deg * kDeg, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll_deg * kDeg, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Series Simulate(const std::vector<State>& states, const Eigen::Vector3d& wind_ned,
                const Eigen::Vector3d& lever, const ProbeMounting& m) {
  Series s;
  const Eigen::Matrix3d body_to_probe = Rotation(m.yaw_deg, m.pitch_deg, m.roll_deg).transpose();
  for (const State& st : states) {
    const Eigen::Matrix3d ned_to_body = Rotation(st.yaw_deg, st.pitch_deg, st.roll_deg).transpose();
    // Probe tip velocity w.r.t. the ground, in body axes; minus the air's; then probe axes.
    const Eigen::Vector3d tip = ned_to_body * st.ground_velocity + st.body_rates.cross(lever);
    const Eigen::Vector3d u_r = body_to_probe * (tip - ned_to_body * wind_ned);
    s.vn.push_back(st.ground_velocity.x());
    s.ve.push_back(st.ground_velocity.y());
    s.vd.push_back(st.ground_velocity.z());
    s.yaw.push_back(st.yaw_deg);
    s.pitch.push_back(st.pitch_deg);
    s.roll.push_back(st.roll_deg);
    s.p.push_back(st.body_rates.x());
    s.q.push_back(st.body_rates.y());
    s.r.push_back(st.body_rates.z());
    s.u.push_back(u_r.x());
    s.v.push_back(u_r.y());
    s.w.push_back(u_r.z());
  }
  return s;
}

const std::vector<State> kManoeuvres = {
    {{18.0, 0.0, 0.0}, 0.0, 2.0, 0.0, {0.0, 0.0, 0.0}},            // straight and level, north
    {{-5.0, 16.0, 0.0}, 107.0, 4.0, 35.0, {0.02, 0.15, 0.3}},      // banked turn
    {{10.0, -12.0, -3.0}, 310.0, 12.0, -5.0, {-0.1, 0.2, -0.05}},  // climbing
    {{0.5, 17.0, 1.5}, 88.0, -6.0, 60.0, {0.8, -0.4, 0.6}},        // steep bank, descending
};

TEST(ComputeWind, ZeroWindGivesZeroInEveryManoeuvre) {
  const Eigen::Vector3d lever(0.65, 0.02, -0.08);
  const ProbeMounting mounting{.roll_deg = 1.0, .pitch_deg = -3.0, .yaw_deg = 0.5};
  const auto s = Simulate(kManoeuvres, Eigen::Vector3d::Zero(), lever, mounting);
  WindOutputs out;
  ASSERT_TRUE(ComputeWind(s.Inputs(lever, mounting), out));
  ASSERT_EQ(out.size(), kManoeuvres.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_NEAR(out.north[i], 0.0, 1e-12) << i;
    EXPECT_NEAR(out.east[i], 0.0, 1e-12) << i;
    EXPECT_NEAR(out.down[i], 0.0, 1e-12) << i;
  }
}

TEST(ComputeWind, RecoversAKnownWindInEveryManoeuvre) {
  const Eigen::Vector3d lever(0.6, 0.0, 0.1), wind(-3.0, 4.5, 0.7);  // NED
  const ProbeMounting mounting{.roll_deg = 0.0, .pitch_deg = 2.0, .yaw_deg = -1.0};
  const auto s = Simulate(kManoeuvres, wind, lever, mounting);
  WindOutputs out;
  ASSERT_TRUE(ComputeWind(s.Inputs(lever, mounting), out));
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_NEAR(out.eastward[i], 4.5, 1e-12);
    EXPECT_NEAR(out.northward[i], -3.0, 1e-12);
    EXPECT_NEAR(out.upward[i], -0.7, 1e-12);  // NED down 0.7 = sinking air
    EXPECT_NEAR(out.speed[i], std::hypot(3.0, 4.5), 1e-12);
    // Blowing towards the south-east: it comes from the north-west, 360 - atan(4.5/3).
    EXPECT_NEAR(out.from_direction_deg[i], 360.0 - std::atan2(4.5, 3.0) / kDeg, 1e-9);
  }
}

TEST(ComputeWind, HeadwindAndCrosswindByHand) {
  // 1: heading north, level, ground speed 15 m/s north, probe reads 20 m/s straight on:
  //    U = (15, 0, 0) - (20, 0, 0) = 5 m/s towards the south: a northerly, from 0 deg.
  // 2: heading north crabbing, ground velocity (20, 3, 0), probe 20 m/s straight on:
  //    U = (0, 3, 0): blowing east, a westerly, from 270 deg.
  // 3: heading east (yaw 90), ground (0, 15, 0), probe (15, -4, 0) in body axes: body y is
  //    south, so U_r in NED is (4, 15, 0) and U = (-4, 0, 0): from the north again.
  Series s;
  s.vn = {15.0, 20.0, 0.0};
  s.ve = {0.0, 3.0, 15.0};
  s.vd = {0.0, 0.0, 0.0};
  s.yaw = {0.0, 0.0, 90.0};
  s.pitch = s.roll = {0.0, 0.0, 0.0};
  s.u = {20.0, 20.0, 15.0};
  s.v = {0.0, 0.0, -4.0};
  s.w = {0.0, 0.0, 0.0};
  WindOutputs out;
  WindInputs in = s.Inputs(Eigen::Vector3d::Zero(), {});
  in.p_rad_s = in.q_rad_s = in.r_rad_s = {};  // no rates: allowed without a lever arm
  ASSERT_TRUE(ComputeWind(in, out));
  EXPECT_NEAR(out.northward[0], -5.0, 1e-12);
  EXPECT_NEAR(out.speed[0], 5.0, 1e-12);
  EXPECT_NEAR(out.from_direction_deg[0], 0.0, 1e-9);
  EXPECT_NEAR(out.eastward[1], 3.0, 1e-12);
  EXPECT_NEAR(out.northward[1], 0.0, 1e-12);
  EXPECT_NEAR(out.from_direction_deg[1], 270.0, 1e-9);
  EXPECT_NEAR(out.northward[2], -4.0, 1e-12);
  EXPECT_NEAR(out.eastward[2], 0.0, 1e-12);
  EXPECT_NEAR(std::fmod(out.from_direction_deg[2] + 180.0, 360.0) - 180.0, 0.0, 1e-9);
}

TEST(ComputeWind, LeverArmTermByHand) {
  // Level, heading north, yawing right at r = 0.2 rad/s with the probe 0.6 m ahead and 0.1 m
  // below the INS: omega x r_B = (0, 0, 0.2) x (0.6, 0, 0.1) = (0, 0.12, 0): the tip moves east
  // at 0.12 m/s. If the probe still reads exactly 20 m/s straight on, the air moves east too.
  Series s;
  s.vn = {20.0};
  s.ve = s.vd = s.yaw = s.pitch = s.roll = {0.0};
  s.p = s.q = {0.0};
  s.r = {0.2};
  s.u = {20.0};
  s.v = s.w = {0.0};
  WindOutputs out;
  ASSERT_TRUE(ComputeWind(s.Inputs({0.6, 0.0, 0.1}, {}), out));
  EXPECT_NEAR(out.eastward[0], 0.12, 1e-15);
  EXPECT_NEAR(out.northward[0], 0.0, 1e-15);
  EXPECT_NEAR(out.upward[0], 0.0, 1e-15);
  // Pitching up (q = 0.5) with the same arm: (0, 0.5, 0) x (0.6, 0, 0.1) = (0.05, 0, -0.3):
  // the tip moves north 0.05 and up 0.3 m/s.
  s.r = {0.0};
  s.q = {0.5};
  ASSERT_TRUE(ComputeWind(s.Inputs({0.6, 0.0, 0.1}, {}), out));
  EXPECT_NEAR(out.northward[0], 0.05, 1e-15);
  EXPECT_NEAR(out.upward[0], 0.3, 1e-15);
}

TEST(FromDirection, MeteorologicalConvention) {
  EXPECT_NEAR(FromDirectionDeg(0.0, -5.0), 0.0, 1e-12);    // northerly blows south
  EXPECT_NEAR(FromDirectionDeg(5.0, 0.0), 270.0, 1e-12);   // westerly blows east
  EXPECT_NEAR(FromDirectionDeg(-5.0, 0.0), 90.0, 1e-12);   // easterly
  EXPECT_NEAR(FromDirectionDeg(0.0, 5.0), 180.0, 1e-12);   // southerly
  EXPECT_NEAR(FromDirectionDeg(-3.0, -3.0), 45.0, 1e-12);  // north-easterly
  for (double e : {1e-300, -1e-300, 0.0}) {
    const double d = FromDirectionDeg(e, -2.0);
    EXPECT_GE(d, 0.0);
    EXPECT_LT(d, 360.0);
  }
  EXPECT_TRUE(std::isnan(FromDirectionDeg(0.0, 0.0)));  // calm: no direction
  EXPECT_TRUE(std::isnan(FromDirectionDeg(NAN, 1.0)));
}

TEST(ComputeWind, ErrorsAndCapacity) {
  const auto s = Simulate(kManoeuvres, Eigen::Vector3d(1, 2, 0), {0.5, 0, 0}, {});
  WindOutputs out;
  WindInputs in = s.Inputs({0.5, 0, 0}, {});
  ASSERT_TRUE(ComputeWind(in, out));
  const double* before = out.from_direction_deg.data();
  ASSERT_TRUE(ComputeWind(in, out));
  EXPECT_EQ(out.from_direction_deg.data(), before);  // no reallocation on the second call

  WindInputs no_rates = in;
  no_rates.p_rad_s = no_rates.q_rad_s = no_rates.r_rad_s = {};
  const auto missing = ComputeWind(no_rates, out);
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("body rates"), std::string::npos);
  WindInputs short_u = in;
  short_u.u = short_u.u.first(2);
  EXPECT_FALSE(ComputeWind(short_u, out));
  WindInputs nan_arm = in;
  nan_arm.lever_arm_m.x() = NAN;
  EXPECT_FALSE(ComputeWind(nan_arm, out));

  // NaN in one sample stays in that sample.
  Series t = s;
  t.u[1] = NAN;
  ASSERT_TRUE(ComputeWind(t.Inputs({0.5, 0, 0}, {}), out));
  EXPECT_TRUE(std::isnan(out.north[1]));
  EXPECT_TRUE(std::isnan(out.from_direction_deg[1]));
  EXPECT_NEAR(out.north[2], 1.0, 1e-12);
}

}  // namespace
}  // namespace probecal::wind
