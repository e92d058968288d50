// Issue 6, the evidence: orbit frequency and peak drop, the comparison with a ground reference,
// altitude profiles and the Monte Carlo wind uncertainty, on series whose answers are known.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "bias_test_flight.hpp"
#include "probecal/core/bias/comparison.hpp"
#include "probecal/core/bias/evidence.hpp"

namespace probecal::bias {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

TEST(BiasEvidence, OrbitFrequencyFromAWrappedHeading) {
  const double rate = 20.0, f = 0.035;
  std::vector<double> heading;
  for (int i = 0; i < 6000; ++i) heading.push_back(std::fmod(360.0 * f * i / rate + 10.0, 360.0));
  auto found = OrbitFrequencyFromHeading(heading, rate);
  ASSERT_TRUE(found) << found.error().ToString();
  EXPECT_NEAR(*found, f, 1e-4);
  heading.resize(800);  // 1.4 laps
  EXPECT_FALSE(OrbitFrequencyFromHeading(heading, rate));
}

TEST(BiasEvidence, PeakDropOfASinusoidScaledDownAHundredfold) {
  const double rate = 20.0, f = 0.035;
  std::vector<double> before, after;
  for (int i = 0; i < 20000; ++i) {
    const double s = std::sin(kTwoPi * f * i / rate);
    const double noise = 0.001 * std::sin(kTwoPi * 3.1 * i / rate);  // far from f
    before.push_back(5.0 + s + noise);
    after.push_back(5.0 + 0.01 * s + noise);
  }
  auto drop = MeasureOrbitPeakDrop(before, after, f, rate);
  ASSERT_TRUE(drop) << drop.error().ToString();
  EXPECT_NEAR(drop->drop_db, 40.0, 0.5);  // amplitude / 100 = power / 1e4
  EXPECT_FALSE(
      MeasureOrbitPeakDrop(std::span(before).first(1000), std::span(after).first(1000), f, rate));
}

flight::SonicSeries Reference(double seconds) {
  flight::SonicSeries r;
  for (int k = 0; k < static_cast<int>(seconds * 20.0); ++k) {
    const double t = 1000.0 + k / 20.0;
    r.time_unix_s.push_back(t);
    r.u.push_back(3.0 + 0.5 * std::sin(kTwoPi * t / 60.0));  // from the west-south-west
    r.v.push_back(1.0);
    r.w.push_back(0.0);
  }
  return r;
}

TEST(BiasEvidence, ComparisonWithAGroundReferenceAtItsSampleTimes) {
  const auto ref = Reference(300.0);
  flight::WindSeries wind;  // the same wind 0.2 m/s stronger towards the east, at 200 Hz
  for (int i = 0; i < 200 * 310; ++i) {
    const double t = 995.0 + i / 200.0;
    wind.time_unix_s.push_back(t);
    wind.eastward.push_back(3.2 + 0.5 * std::sin(kTwoPi * t / 60.0));
    wind.northward.push_back(1.0);
  }
  auto c = CompareWithReference(wind, ref, 0.0);
  ASSERT_TRUE(c) << c.error().ToString();
  EXPECT_EQ(c->speed.pairs, ref.size());
  EXPECT_NEAR(c->speed.mean_difference, 0.19, 0.02);  // |(3.2, 1)| - |(3, 1)| with the swing
  EXPECT_GT(c->speed.correlation, 0.999);
  EXPECT_LT(c->speed.band_high - c->speed.band_low, 0.05);
  // From 252.6 instead of 251.6 deg (more from the west) on average.
  EXPECT_NEAR(c->direction.mean_difference, 1.08, 0.1);
  auto blocks = CompareWithReference(wind, ref, 10.0);
  ASSERT_TRUE(blocks);
  EXPECT_EQ(blocks->speed.pairs, 30U);
  EXPECT_NEAR(blocks->speed.mean_difference, c->speed.mean_difference, 0.01);
  // No overlap in time: an error, not a number.
  for (double& t : wind.time_unix_s) t += 1e4;
  auto none = CompareWithReference(wind, ref, 0.0);
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find("pairs"), std::string::npos);
}

TEST(BiasEvidence, AltitudeProfileBinsSpeedAndDirection) {
  flight::WindSeries wind;
  for (int i = 0; i < 2000; ++i) {
    const bool high = i >= 1000;
    wind.altitude_m.push_back(high ? 105.0 : 42.0);
    wind.eastward.push_back(high ? 6.0 : 0.0);    // towards the east: from 270
    wind.northward.push_back(high ? 0.0 : -3.0);  // towards the south: from 0
  }
  wind.time_unix_s.resize(2000, 0.0);
  auto p = AltitudeProfile(wind, 20.0, 100);
  ASSERT_TRUE(p) << p.error().ToString();
  ASSERT_EQ(p->size(), 2U);
  EXPECT_DOUBLE_EQ((*p)[0].altitude_m, 50.0);
  EXPECT_NEAR((*p)[0].speed_mps, 3.0, 1e-12);
  EXPECT_NEAR((*p)[0].from_direction_deg, 0.0, 1e-9);
  EXPECT_DOUBLE_EQ((*p)[1].altitude_m, 110.0);
  EXPECT_NEAR((*p)[1].from_direction_deg, 270.0, 1e-9);
  EXPECT_FALSE(AltitudeProfile(wind, 20.0, 5000));
  EXPECT_FALSE(AltitudeProfile(wind, 0.0));
}

// A known input propagates to a known output: a velocity error alone gives its own sigma in each
// component; a heading error alone rotates the relative wind, sigma = airspeed * sigma_psi.
TEST(BiasEvidence, MonteCarloPropagatesKnownErrors) {
  static const auto f = bias_test::SimulateAligned(bias_test::LaminarOrbit(330.0, 26), "mc");
  ASSERT_TRUE(f.ok);
  const BiasParameters truth{-6.4, 0.9, 2.1, 1.07, -0.045};
  const std::array<double, kParameters> none{};
  WindUncertaintyOptions o;
  o.draws = 40;
  o.heading_deg = o.pitch_roll_deg = o.flow_angle_deg = o.q_fraction = 0.0;
  o.velocity_mps = 0.05;
  auto v = MonteCarloWindUncertainty(f.config, f.aligned, f.calibration, truth, none, o);
  ASSERT_TRUE(v) << v.error().ToString();
  EXPECT_NEAR(v->median_east, 0.05, 0.012);  // 40 draws: sd of a sd ~ 11 %
  EXPECT_NEAR(v->median_up, 0.05, 0.012);
  o.velocity_mps = 0.0;
  o.heading_deg = 0.3;
  auto h = MonteCarloWindUncertainty(f.config, f.aligned, f.calibration, truth, none, o);
  ASSERT_TRUE(h) << h.error().ToString();
  const double horizontal = std::hypot(h->median_east, h->median_north);
  EXPECT_NEAR(horizontal, 18.5 * 0.3 * std::numbers::pi / 180.0, 0.03);
  EXPECT_LT(h->median_up, 0.005);  // heading does not move the vertical wind
  o.draws = 3;
  EXPECT_FALSE(MonteCarloWindUncertainty(f.config, f.aligned, f.calibration, truth, none, o));
}

}  // namespace
}  // namespace probecal::bias
