// Issue 7: loiter levels and profile slabs from an altitude series, visits of one altitude
// numbered, the manual override, and the errors.
#include "probecal/core/profile/levels.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "probecal/core/output/profile_netcdf.hpp"
#include "probecal/core/profile/flight_profile.hpp"
#include "probecal/core/profile/level_statistics.hpp"

namespace probecal::profile {
namespace {

// 10 Hz: 100 m for 120 s, climb at 2 m/s to 140 m, 120 s there, back down to 100 m, 120 s.
void SteppedTrack(std::vector<double>& t, std::vector<double>& z) {
  double alt = 100.0;
  const auto hold = [&](double s) {
    for (int i = 0; i < static_cast<int>(s * 10); ++i) {
      t.push_back(t.empty() ? 0.0 : t.back() + 0.1);
      z.push_back(alt);
    }
  };
  const auto move = [&](double to) {
    while (std::abs(alt - to) > 1e-9) {
      alt += std::clamp(to - alt, -0.2, 0.2);
      t.push_back(t.back() + 0.1);
      z.push_back(alt);
    }
  };
  hold(120.0);
  move(140.0);
  hold(120.0);
  move(100.0);
  hold(120.0);
}

TEST(ProfileLevels, LoiterLevelsWithVisitsNumbered) {
  std::vector<double> t, z;
  SteppedTrack(t, z);
  auto levels = FindLevels(t, z);
  ASSERT_TRUE(levels) << levels.error().ToString();
  ASSERT_EQ(levels->size(), 3U);
  EXPECT_NEAR((*levels)[0].altitude_mean_m, 100.0, 1e-9);
  EXPECT_NEAR((*levels)[1].altitude_mean_m, 140.0, 1e-9);
  EXPECT_EQ((*levels)[0].visit, 1);
  EXPECT_EQ((*levels)[1].visit, 1);
  EXPECT_EQ((*levels)[2].visit, 2);     // 100 m again
  EXPECT_GE((*levels)[1].t0_s, 140.0);  // after the 20 s climb
  EXPECT_LE((*levels)[1].t1_s, 260.0);
  EXPECT_GT((*levels)[1].duration_s(), 100.0);
}

TEST(ProfileLevels, ASpiralAscentIsCutIntoAltitudeSlabs) {
  std::vector<double> t, z;
  for (int i = 0; i < 1500; ++i) {  // 150 s at 1 m/s from 20 m
    t.push_back(0.1 * i);
    z.push_back(20.0 + 0.1 * i);
  }
  auto levels = FindLevels(t, z);
  ASSERT_TRUE(levels) << levels.error().ToString();
  ASSERT_GE(levels->size(), 12U);
  for (const auto& l : *levels) {
    EXPECT_EQ(l.kind, LevelKind::kAscent);
    EXPECT_LE(l.altitude_max_m - l.altitude_min_m, 10.5);
  }
}

TEST(ProfileLevels, ManualSpansAndErrors) {
  std::vector<double> t, z;
  SteppedTrack(t, z);
  const std::vector<std::array<double, 2>> spans = {{10.0, 100.0}, {150.0, 250.0}};
  auto levels = LevelsFromSpans(t, z, spans);
  ASSERT_TRUE(levels) << levels.error().ToString();
  ASSERT_EQ(levels->size(), 2U);
  EXPECT_NEAR((*levels)[0].t0_s, 10.0, 0.1);
  EXPECT_NEAR((*levels)[1].altitude_mean_m, 140.0, 1e-9);
  const std::vector<std::array<double, 2>> outside = {{5000.0, 6000.0}};
  auto bad = LevelsFromSpans(t, z, outside);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("5000.0:6000.0"), std::string::npos);
  std::vector<double> climbing(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) climbing[i] = 0.6 * t[i];  // never level, too slow
  EXPECT_FALSE(FindLevels(t, climbing));
  EXPECT_FALSE(FindLevels(std::span(t).first(5), std::span(z).first(5)));
  LevelOptions o;
  o.trim_s = 40.0;
  EXPECT_FALSE(o.Validate());
}

TEST(ProfileLevels, ReynoldsStressOfAKnownField) {
  // u1 along a wind from the west (towards the east), u3 = -0.5 u1: <u1 u3> = -0.5 <u1^2>.
  std::vector<double> e, n, u;
  for (int i = 0; i < 1000; ++i) {
    const double f = (i % 2 == 0 ? 1.0 : -1.0) * 0.4;
    e.push_back(5.0 + f);
    n.push_back(0.0);
    u.push_back(-0.5 * f);
  }
  auto r = ComputeReynoldsStress(e, n, u);
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->u1u1, 0.16, 1e-12);
  EXPECT_NEAR(r->u3u3, 0.04, 1e-12);
  EXPECT_NEAR(r->u1u3, -0.08, 1e-12);
  EXPECT_NEAR(r->u2u2, 0.0, 1e-12);
  EXPECT_NEAR(r->Tke(), 0.1, 1e-12);
  EXPECT_FALSE(
      ComputeReynoldsStress(std::span(e).first(5), std::span(n).first(5), std::span(u).first(5)));
}

TEST(ProfileLevels, SpectraFileHasTheReferenceLineAndTheProbeGain) {
  FlightProfile p;
  p.levels.resize(1);
  for (auto& s : p.levels[0].spectra) {  // exactly -5/3 through 2 at 1 Hz
    for (double f : {0.5, 1.0, 2.0, 4.0}) {
      s.frequency_hz.push_back(f);
      s.density.push_back(2.0 * std::pow(f, -5.0 / 3.0));
    }
  }
  FrequencyResponse r;
  r.natural_frequency_hz = 4.0;
  r.damping_ratio = 0.5;
  const std::string csv = output::WriteSpectraCsv(p, 0.5, 2.0, &r);
  // The reference equals the spectrum; at f = f_n the gain of zeta 0.5 is 1 / (2 zeta)^2 = 1.
  EXPECT_NE(csv.find("0,u1,4,0.198425,0.198425,1\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("0,u3,0.5,6.3496,6.3496,"), std::string::npos) << csv;
  EXPECT_EQ(output::WriteSpectraCsv(p, 0.5, 2.0).find("probe_power_gain"), std::string::npos);
}

TEST(ProfileLevels, GroundReferenceInFiveMinuteIntervals) {
  // 20 Hz for 900 s from the west at 4 m/s, u3 = -0.5 u1; the last interval mostly missing.
  flight::SonicSeries sonic;
  for (int i = 0; i < 20 * 900; ++i) {
    const double t = 1.0e9 + i / 20.0;
    if (t - 1.0e9 > 650.0) continue;
    const double f = (i % 2 == 0 ? 1.0 : -1.0) * 0.4;
    sonic.time_unix_s.push_back(t);
    sonic.u.push_back(4.0 + f);
    sonic.v.push_back(0.0);
    sonic.w.push_back(-0.5 * f);
  }
  auto r = ReferenceIntervals(sonic, 300.0);
  ASSERT_TRUE(r) << r.error().ToString();
  ASSERT_EQ(r->size(), 2U);  // 600-650 s holds less than half of its interval
  for (const auto& i : *r) {
    EXPECT_EQ(i.samples, 6000U);
    EXPECT_NEAR(i.speed_mps, 4.0, 1e-9);
    EXPECT_NEAR(i.from_direction_deg, 270.0, 1e-9);
    EXPECT_NEAR(i.stress.u1u3, -0.08, 1e-9);
    EXPECT_NEAR(i.stress.Tke(), 0.1, 1e-9);
  }
  EXPECT_DOUBLE_EQ((*r)[1].t0_unix_s - (*r)[0].t0_unix_s, 300.0);
  EXPECT_FALSE(ReferenceIntervals(sonic, 0.0));
}

TEST(ProfileLevels, TwoAircraftAgreeWhereTheirLevelsOverlap) {
  const auto level = [](double altitude, double speed, double from, double tke, double t0) {
    LevelStatistics s;
    s.level.altitude_mean_m = altitude;
    s.level.t0_s = t0;
    s.level.t1_s = t0 + 100.0;
    s.speed_mps = speed;
    s.from_direction_deg = from;
    s.tke_m2_s2 = tke;
    return s;
  };
  FlightProfile a, b;
  a.levels = {level(50.0, 5.0, 350.0, 0.5, 0.0), level(100.0, 6.0, 0.0, 0.4, 200.0)};
  b.levels = {level(52.0, 5.5, 10.0, 0.6, 30.0), level(140.0, 7.0, 0.0, 0.3, 230.0)};
  const auto g = CompareAircraft(a, b);
  ASSERT_EQ(g.size(), 1U);
  EXPECT_EQ(g[0].altitude_a_m, 50.0);
  EXPECT_EQ(g[0].altitude_b_m, 52.0);
  EXPECT_NEAR(g[0].speed_difference_mps, 0.5, 1e-12);
  EXPECT_NEAR(g[0].direction_difference_deg, 20.0, 1e-9);  // across north, wrapped
  EXPECT_NEAR(g[0].tke_difference_m2_s2, 0.1, 1e-12);
  EXPECT_NEAR(g[0].time_offset_s, 30.0, 1e-12);
  const auto trend = TrendOverVisits(a.levels, 5.0);
  ASSERT_EQ(trend.size(), 2U);
  EXPECT_NEAR(trend[0].speed_mps, 5.0, 1e-9);
  EXPECT_NEAR(trend[0].from_direction_deg, 350.0, 1e-9);
}

}  // namespace
}  // namespace probecal::profile
