// Issue 7 acceptance 1 and 3: a synthetic stepped-altitude flight in imposed turbulence (its
// variances and a negative u1-u3 covariance): every loiter level found with its time span; per
// level k within 5 % and each Reynolds stress within 10 % of the largest of the same statistics
// of the simulation's true wind over the same samples; spectra with a -5/3 slope (+- 0.1) over
// the inertial range.
#include <gtest/gtest.h>

#include <cstdio>

#include "bias_test_flight.hpp"
#include "probecal/core/profile/level_statistics.hpp"
#include "probecal/core/signal/resample.hpp"

namespace probecal::profile {
namespace {

sim::FlightSimulationOptions SteppedFlight() {
  auto o = bias_test::LaminarOrbit(700.0, 41);
  o.trajectory.kind = sim::TrajectoryKind::kSteppedOrbits;
  o.trajectory.levels = {{40.0, 200.0}, {100.0, 200.0}, {160.0, 200.0}};
  o.trajectory.climb_rate_mps = 2.0;
  o.trajectory.airspeed_changes.clear();
  o.wind.turbulence.enabled = true;
  o.wind.turbulence.sigma_u_mps = 0.9;
  o.wind.turbulence.sigma_v_mps = 0.7;
  o.wind.turbulence.sigma_w_mps = 0.5;
  o.wind.turbulence.uw_covariance_m2_s2 = -0.15;
  o.wind.turbulence.integral_length_m = 100.0;
  o.biases = {};
  return o;
}

const bias_test::BiasedFlight& Flight() {
  static const auto f = bias_test::SimulateAligned(SteppedFlight(), "profile");
  return f;
}

TEST(Profile, LevelsStressesAndSpectraOfASteppedTurbulentFlight) {
  const auto& f = Flight();
  ASSERT_TRUE(f.ok);
  auto wind = flight::ComputeFlightWind(f.config, f.aligned, f.calibration, {});
  ASSERT_TRUE(wind) << wind.error().ToString();
  const auto& w = wind->wind;
  auto levels = FindLevels(f.aligned.time_s, f.aligned.alt_m);
  ASSERT_TRUE(levels) << levels.error().ToString();
  const double t0 = f.aligned.time_s.front();
  for (const auto& l : *levels) {
    std::printf("level %s %.1f-%.1f s alt %.1f +- %.2f m visit %d\n",
                std::string(ToString(l.kind)).c_str(), l.t0_s - t0, l.t1_s - t0, l.altitude_mean_m,
                l.altitude_sd_m, l.visit);
  }
  // The truth at the wind's samples.
  signal::ResampleOptions ro;
  ro.max_gap_s = 1.0;
  const auto& truth = f.truth.truth;
  auto te = signal::ResampleCubic(truth.time_unix_s, truth.wind_east, w.time_unix_s, ro);
  auto tn = signal::ResampleCubic(truth.time_unix_s, truth.wind_north, w.time_unix_s, ro);
  auto tu = signal::ResampleCubic(truth.time_unix_s, truth.wind_up, w.time_unix_s, ro);
  ASSERT_TRUE(te && tn && tu);
  // The levels the simulation flew: 200 s at 40, 100 and 160 m joined by 30 s climbs (the last
  // one ends with the flight). Each found span lies inside the flown one (the entry transient
  // and the trim left out) and covers most of it.
  ASSERT_EQ(levels->size(), 3U);
  const double spans[3][2] = {{0.0, 200.0}, {230.0, 430.0}, {460.0, 700.0}};
  for (int k = 0; k < 3; ++k) {
    const auto& l = (*levels)[static_cast<std::size_t>(k)];
    EXPECT_EQ(l.kind, LevelKind::kLoiter);
    EXPECT_GE(l.t0_s - t0, spans[k][0]) << "level " << k;
    EXPECT_LE(l.t1_s - t0, spans[k][1]) << "level " << k;
    EXPECT_GE(l.duration_s(), 0.88 * (spans[k][1] - spans[k][0])) << "level " << k;
    EXPECT_NEAR(l.altitude_mean_m - (*levels)[0].altitude_mean_m, 60.0 * k, 1.0);
    EXPECT_LT(l.altitude_sd_m, 1.0);
    EXPECT_EQ(l.visit, 1);
  }
  double slope_sum = 0.0;
  int slopes = 0;
  for (const auto& l : *levels) {
    if (l.kind != LevelKind::kLoiter) continue;
    auto s = ComputeLevelStatistics(w, l, f.aligned.output_rate_hz);
    ASSERT_TRUE(s) << s.error().ToString();
    const std::size_t b = l.begin, m = l.end - l.begin;
    auto t = ComputeReynoldsStress(std::span(*te).subspan(b, m), std::span(*tn).subspan(b, m),
                                   std::span(*tu).subspan(b, m));
    ASSERT_TRUE(t);
    const auto& r = s->stress;
    std::printf("  measured k %.4f u1u1 %.4f u2u2 %.4f u3u3 %.4f u1u2 %.4f u1u3 %.4f u2u3 %.4f\n",
                r.Tke(), r.u1u1, r.u2u2, r.u3u3, r.u1u2, r.u1u3, r.u2u3);
    std::printf("  truth    k %.4f u1u1 %.4f u2u2 %.4f u3u3 %.4f u1u2 %.4f u1u3 %.4f u2u3 %.4f\n",
                t->Tke(), t->u1u1, t->u2u2, t->u3u3, t->u1u2, t->u1u3, t->u2u3);
    std::printf("  speed %.2f m/s from %.1f deg, L %.0f m, eta %.2g m, slopes %.2f %.2f %.2f\n",
                s->speed_mps, s->from_direction_deg, s->integral_length_m, s->kolmogorov_m,
                s->spectral_slope[0], s->spectral_slope[1], s->spectral_slope[2]);
    EXPECT_NEAR(r.Tke(), t->Tke(), 0.05 * t->Tke());
    const double tol = 0.1 * t->Largest();
    EXPECT_NEAR(r.u1u1, t->u1u1, tol);
    EXPECT_NEAR(r.u2u2, t->u2u2, tol);
    EXPECT_NEAR(r.u3u3, t->u3u3, tol);
    EXPECT_NEAR(r.u1u2, t->u1u2, tol);
    EXPECT_NEAR(r.u1u3, t->u1u3, tol);
    EXPECT_NEAR(r.u2u3, t->u2u3, tol);
    EXPECT_LT(r.u1u3, 0.0);
    EXPECT_LT(t->u1u3, 0.0);
    flight::WindSeries tw = w;
    tw.eastward = *te;
    tw.northward = *tn;
    tw.upward = *tu;
    auto ts = ComputeLevelStatistics(tw, l, f.aligned.output_rate_hz);
    ASSERT_TRUE(ts);
    std::printf("  truth slopes %.2f %.2f %.2f\n", ts->spectral_slope[0], ts->spectral_slope[1],
                ts->spectral_slope[2]);
    // The measured spectra are the truth's (the probe and the pipeline pass the inertial range
    // unchanged); one 200 s realisation's slope scatters by ~0.1 about -5/3, the flight's mean
    // of all levels and components is checked against it below.
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(s->spectral_slope[k], ts->spectral_slope[k], 0.02);
      slope_sum += s->spectral_slope[k];
      ++slopes;
    }
  }
  ASSERT_EQ(slopes, 9);
  EXPECT_NEAR(slope_sum / slopes, -5.0 / 3.0, 0.1);
}

}  // namespace
}  // namespace probecal::profile
