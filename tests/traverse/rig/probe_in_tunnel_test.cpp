// The simulated tunnel: probe pressures follow the traverse through the documented kinematics,
// settle with the configured lag, carry the configured noise; a replayed calibration reproduces
// the probe it came from; channel conversions invert.
#include "probecal/traverse/probe_in_tunnel.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "probecal/core/units.hpp"

namespace probecal::traverse {
namespace {

TunnelConditions Quiet() {
  TunnelConditions t;
  t.drift_fraction = 0.0;
  t.turbulence_fraction = 0.0;
  t.noise_pa = 0.0;
  return t;
}

std::vector<SimulatedChannel> FiveHolesAndPitot() {
  std::vector<SimulatedChannel> ch;
  for (int r = 0; r < 5; ++r) ch.push_back({static_cast<ChannelRole>(r), r, {}, 0.0});
  ch.push_back({ChannelRole::kTotal, 5, {}, 0.0});
  return ch;
}

TEST(ProbeInTunnel, PressuresFollowTheTraverseThroughTheKinematics) {
  auto motors = std::make_shared<MotorPositions>();
  StageMotors stage;
  stage.pitch_steps_per_degree = stage.yaw_steps_per_degree = 100.0;
  TraverseKinematics k;  // yaw outer
  auto probe = std::make_shared<HemisphereProbe>();
  ProbeInTunnel tunnel(probe, motors, k, stage, Quiet(), FiveHolesAndPitot(), 16);
  motors->Set(1, 800.0);   // pitch stage 8 deg
  motors->Set(2, -500.0);  // yaw stage -5 deg
  std::vector<double> out(16);
  tunnel.Sample(Nanoseconds{0}, out);
  const FlowAngles flow = k.FlowFromStage({8.0, -5.0});
  const HolePressures want = HemisphereProbeModel().Pressures(flow, 600.0, 0.0);
  EXPECT_NEAR(out[0], want.centre, 1e-9);
  EXPECT_NEAR(out[1], want.right, 1e-9);
  EXPECT_NEAR(out[3], want.down, 1e-9);
  EXPECT_NEAR(out[5], 600.0, 1e-9);
  EXPECT_GT(out[3], out[4]);  // alpha > 0: the lower hole reads more
  EXPECT_GT(out[1], out[2]);  // yaw stage -5 (nose left): beta > 0, air from starboard
  EXPECT_EQ(out[10], 0.0);    // unmapped channels read 0
  EXPECT_NEAR(units::RadToDeg(tunnel.CurrentFlow().alpha_rad), 8.0, 1e-12);
}

TEST(ProbeInTunnel, FirstOrderLagAndNoise) {
  auto motors = std::make_shared<MotorPositions>();
  StageMotors stage;
  stage.pitch_steps_per_degree = 100.0;
  TunnelConditions t = Quiet();
  t.lag_time_constant_s = 0.2;
  ProbeInTunnel tunnel(std::make_shared<HemisphereProbe>(), motors, {}, stage, t,
                       FiveHolesAndPitot(), 8);
  std::vector<double> out(8);
  tunnel.Sample(Nanoseconds{0}, out);
  const double before = out[3];
  motors->Set(1, 1500.0);  // a 15 deg step in pitch
  const double after = HemisphereProbeModel().PressuresDeg(15.0, 0.0, 600.0, 0.0).down;
  tunnel.Sample(FromSeconds(0.2), out);  // one time constant later: 63 %
  EXPECT_NEAR((out[3] - before) / (after - before), 1.0 - std::exp(-1.0), 1e-9);
  tunnel.Sample(FromSeconds(4.0), out);  // twenty time constants: settled
  EXPECT_NEAR(out[3], after, 1e-3);

  TunnelConditions noisy = Quiet();
  noisy.noise_pa = 2.0;
  noisy.lag_time_constant_s = 0.0;
  ProbeInTunnel n(std::make_shared<HemisphereProbe>(), motors, {}, stage, noisy,
                  FiveHolesAndPitot(), 8);
  double sum = 0.0, sum2 = 0.0;
  const int count = 4000;
  for (int i = 0; i < count; ++i) {
    n.Sample(FromSeconds(0.001 * i), out);
    const double e = out[5] - 600.0;
    sum += e;
    sum2 += e * e;
  }
  EXPECT_NEAR(std::sqrt(sum2 / count), 2.0, 0.1);
  EXPECT_NEAR(sum / count, 0.0, 0.1);
}

TEST(ProbeInTunnel, RatiometricSensorOutputsVolts) {
  auto motors = std::make_shared<MotorPositions>();
  ChannelConversion sensor;
  sensor.kind = ChannelConversion::Kind::kRatiometric;
  sensor.p_min_pa = -1000.0;
  sensor.p_max_pa = 1000.0;
  std::vector<SimulatedChannel> ch = {{ChannelRole::kTotal, 0, sensor, 0.0}};
  ProbeInTunnel tunnel(std::make_shared<HemisphereProbe>(), motors, {}, {}, Quiet(), ch, 2);
  std::vector<double> out(2);
  tunnel.Sample(Nanoseconds{0}, out);
  // 600 Pa on a +-1000 Pa sensor: 0.1 + 0.8 * 0.8 = 0.74 of 5 V.
  EXPECT_NEAR(out[0], 3.7, 1e-12);
  EXPECT_NEAR(sensor.ToPascal(out[0], 5.0), 600.0, 1e-9);
}

TEST(CalibrationReplayProbe, ReproducesTheProbeItWasBuiltFrom) {
  const HemisphereProbeModel truth;
  std::vector<ReplayPoint> points;
  for (double a = -21.0; a <= 21.0; a += 1.5) {
    for (double b = -21.0; b <= 21.0; b += 1.5) {
      points.push_back({a, b, truth.PressuresDeg(a, b, 1.0, 0.0)});
    }
  }
  auto replay = CalibrationReplayProbe::FromPoints(points, "grid");
  ASSERT_TRUE(replay) << replay.error().ToString();
  for (double a : {-13.3, 0.7, 9.1}) {
    for (double b : {-17.9, 2.2, 11.6}) {
      const HolePressures got =
          (*replay)->Coefficients(FlowAngles{units::DegToRad(a), units::DegToRad(b)});
      const HolePressures want = truth.PressuresDeg(a, b, 1.0, 0.0);
      EXPECT_NEAR(got.centre, want.centre, 2e-4);
      EXPECT_NEAR(got.down, want.down, 2e-4);
      EXPECT_NEAR(got.left, want.left, 2e-4);
    }
  }
  // Beyond the calibrated cone the probe is held at the edge, not extrapolated.
  const HolePressures edge = (*replay)->Coefficients(FlowAngles{units::DegToRad(60.0), 0.0});
  EXPECT_TRUE(std::isfinite(edge.centre));
  EXPECT_FALSE(CalibrationReplayProbe::FromPoints({}, "empty"));
}

TEST(ChannelMap, ConvertsBlocksAndFlagsSaturation) {
  ChannelMap map;
  for (int r = 0; r < 5; ++r) map.channel[r] = 2 * r;
  map.channel[static_cast<int>(ChannelRole::kTotal)] = 11;
  map.channel[static_cast<int>(ChannelRole::kStatic)] = 12;
  ASSERT_TRUE(map.Validate());
  EXPECT_EQ(map.ScanChannels(), (std::vector<int>{0, 2, 4, 6, 8, 11, 12}));
  PressureBlock b;
  b.frames = 2;
  b.channels = 7;
  b.values = {1, 2, 3, 4, 5, 600, 10, 1, 2, 3, 4, 5, 610, 10};
  b.device_time_s = {0.0, 0.01};
  b.frame_index = {7, 8};
  auto s = map.Convert(b);
  ASSERT_TRUE(s) << s.error().ToString();
  EXPECT_EQ(s->size(), 2U);
  EXPECT_DOUBLE_EQ(s->hole_pa[4][1], 5.0);
  EXPECT_DOUBLE_EQ(s->dynamic_pa[0], 590.0);  // total - static
  EXPECT_EQ(s->flags & kBlockSaturated, 0U);
  // Two roles on one channel, a missing hole: refused.
  ChannelMap bad = map;
  bad.channel[1] = 0;
  EXPECT_FALSE(bad.Validate());
  bad = map;
  bad.channel[3].reset();
  EXPECT_FALSE(bad.Validate());
  // A ratiometric sensor at its rail is saturated.
  ChannelMap volts = map;
  volts.conversion[0].kind = ChannelConversion::Kind::kRatiometric;
  b.values[0] = 5.0;
  auto sat = volts.Convert(b);
  ASSERT_TRUE(sat);
  EXPECT_NE(sat->flags & kBlockSaturated, 0U);
}

}  // namespace
}  // namespace probecal::traverse
