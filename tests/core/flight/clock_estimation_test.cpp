// Issue 24: the clock estimators on synthetic signals with known answers and realistic
// imperfections (GPS records stamped after their fix, a reference seen through a read-period
// mean and a first-order lag, drifting clocks, white noise), over several seeds.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "probecal/core/flight/clock_estimation.hpp"

namespace probecal::flight {
namespace {

// A smooth airspeed with gusts: a sum of sines (0.02-3 Hz) around 18 m/s, phases from the seed.
class Airspeed {
 public:
  explicit Airspeed(std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> phase(0.0, 6.283185307179586);
    for (double& p : phase_) p = phase(rng);
  }
  double operator()(double t) const {
    double v = 18.0;
    for (std::size_t i = 0; i < kF.size(); ++i) {
      v += 0.6 / (1.0 + 4.0 * kF[i]) * std::sin(6.283185307179586 * kF[i] * t + phase_[i]);
    }
    return v;
  }

 private:
  static constexpr std::array<double, 8> kF = {0.02, 0.05, 0.13, 0.31, 0.7, 1.3, 2.1, 3.0};
  std::array<double, 8> phase_{};
};

TEST(EstimateUtcTie, Issue24FollowsTheUpperEnvelopeNotTheMedian) {
  // Records stamped 0-4 ms after their fix: the median of UTC - TimeUS is 2 ms late; the
  // envelope is not. A 20 ppm drift of the boot clock and one record stamped early by a glitch.
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> late(0.0, 0.004);
    std::vector<double> boot, utc;
    const double utc0 = 1.7e9, boot0 = 95.0, drift = 20e-6;
    for (int m = 0; m < 1500; ++m) {
      const double t = 0.2 * m;  // true seconds since the first fix
      utc.push_back(utc0 + t);
      boot.push_back(boot0 + (t + late(rng)) * (1.0 + drift));
    }
    boot[700] -= 0.5;  // a glitch: stamped before its fix
    auto tie = EstimateUtcTie(boot, utc);
    ASSERT_TRUE(tie) << tie.error().ToString();
    const double c = tie->line.centre_s;
    const double truth = utc0 + (c - boot0) / (1.0 + drift) - c;
    EXPECT_NEAR(tie->line.offset_s, truth, 0.0005) << seed;
    EXPECT_LE(std::abs(tie->line.offset_s - truth), 3.0 * tie->line.offset_sigma_s + 2e-5);
    EXPECT_NEAR(tie->line.drift_ppm, -20.0, 1.0);  // UTC runs slow against a fast boot clock
    EXPECT_NEAR(tie->median_latency_s, 0.002, 0.0005);
  }
}

TEST(ApplyDriftPrior, ShrinksANoisyDriftAndKeepsAGivenOne) {
  LinearClockFit f;
  f.drift_ppm = 60.0;
  f.drift_sigma_ppm = 30.0;
  ApplyDriftPrior(f, 30.0);
  EXPECT_NEAR(f.drift_ppm, 30.0, 1e-9);
  EXPECT_NEAR(f.drift_sigma_ppm, 30.0 / std::sqrt(2.0), 1e-9);
  LinearClockFit given;
  given.drift_ppm = 12.0;
  given.drift_sigma_ppm = 0.0;
  ApplyDriftPrior(given, 30.0);
  EXPECT_EQ(given.drift_ppm, 12.0);
}

struct Reference {
  std::vector<double> x;  // the stream's signal at 400 Hz on its clock
  std::vector<double> t, y;
};

// The stream clock s, reference time t = s + offset + drift (s - 100). The reference: the signal
// through a first-order lag tau, the mean over each 0.1 s read period, plus noise.
Reference MakeReference(double offset, double drift_ppm, double tau, double noise,
                        std::uint64_t seed) {
  Reference r;
  const double dt = 0.0025;
  const auto n = static_cast<std::size_t>(300.0 / dt);
  r.x.resize(n);
  std::vector<double> lagged(n);
  const Airspeed airspeed(seed);
  double z = airspeed(0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) * dt;
    r.x[i] = airspeed(s);
    // Sub-stepped exact lag so the reference does not share the fit's discretisation.
    for (int k = 1; k <= 10; ++k) {
      const double u = airspeed(s - dt + k * dt / 10.0);
      z = tau > 0.0 ? u + (z - u) * std::exp(-dt / 10.0 / tau) : u;
    }
    lagged[i] = z;
  }
  std::mt19937_64 rng(seed + 100);
  std::normal_distribution<double> e(0.0, noise);
  const double k = 1e-6 * drift_ppm;
  for (double t = 20.0 + offset; t < 290.0 + offset; t += 0.1) {
    const double s = (t - offset + k * 100.0) / (1.0 + k);  // the stream time of the read
    double sum = 0.0;
    int count = 0;
    for (double u = s - 0.1 + 0.01; u <= s + 1e-9; u += 0.02) {  // 50 Hz sensor samples
      sum += lagged[static_cast<std::size_t>(std::lround(u / dt))];
      ++count;
    }
    r.t.push_back(t);
    r.y.push_back(sum / count + e(rng));
  }
  return r;
}

TEST(FitReferenceResponse, Issue24EstimatesTheLagWithTheOffset) {
  // Lags 0, 0.3, 0.5 s: a plain correlation is late by about the lag; the fit is not, and its
  // uncertainty covers its error. (The signal is mostly slow, where a lag is nearly a shift: the
  // offset is known to ~10 ms, and the fit says so.)
  for (double tau : {0.0, 0.3, 0.5}) {
    for (std::uint64_t seed = 1; seed <= 2; ++seed) {
      const double offset = 37.25, drift = 15.0;
      const Reference r = MakeReference(offset, drift, tau, 0.05, seed);
      ReferenceResponseOptions o;
      o.average = ReferenceAverage::kSincePreviousRecord;
      auto fit = FitReferenceResponse(0.0, 0.0025, r.x, r.t, r.y, offset - 0.4, o);
      ASSERT_TRUE(fit) << fit.error().ToString();
      const double truth = offset + 1e-6 * drift * (fit->clock.centre_s - 100.0);
      EXPECT_NEAR(fit->clock.offset_s, truth, 0.02) << "tau " << tau << " seed " << seed;
      EXPECT_LE(std::abs(fit->clock.offset_s - truth), 3.0 * fit->clock.offset_sigma_s)
          << "tau " << tau << " seed " << seed;
      EXPECT_NEAR(fit->time_constant_s, tau, 0.05);
      EXPECT_NEAR(fit->average_s, 0.1, 1e-6);
      EXPECT_GT(fit->correlation, 0.95);
    }
  }
}

TEST(FitReferenceResponse, AGivenLagIsKeptAndBadOptionsAreRefused) {
  const Reference r = MakeReference(5.0, 0.0, 0.3, 0.0, 4);
  ReferenceResponseOptions o;
  o.average = ReferenceAverage::kSincePreviousRecord;
  o.time_constant_s = 0.3;
  o.drift_ppm = 0.0;
  auto fit = FitReferenceResponse(0.0, 0.0025, r.x, r.t, r.y, 5.3, o);
  ASSERT_TRUE(fit) << fit.error().ToString();
  EXPECT_EQ(fit->time_constant_s, 0.3);
  EXPECT_FALSE(fit->time_constant_estimated);
  EXPECT_NEAR(fit->clock.offset_s, 5.0, 0.001);
  o.max_time_constant_s = -1.0;
  o.time_constant_s.reset();
  EXPECT_FALSE(FitReferenceResponse(0.0, 0.0025, r.x, r.t, r.y, 5.0, o));
}

TEST(FitVelocityTie, Issue24TiesTheInsByItsVelocitiesOnAnOrbit) {
  // An orbit's velocity turns all the time: the three axes at the 5 Hz fixes pin the INS clock
  // to well under a millisecond, noisy INS and GPS velocities notwithstanding.
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> ins_noise(0.0, 0.02), gps_noise(0.0, 0.1);
    const double offset = 54.0, w = 6.283185307179586 / 28.0;
    std::vector<double> it, vn, ve, vd, gt, gn, ge, gd;
    for (int k = 0; k < 60000; ++k) {
      const double s = 0.005 * k;
      it.push_back(s);
      vn.push_back(18.0 * std::cos(w * s) + 3.0 + ins_noise(rng));
      ve.push_back(18.0 * std::sin(w * s) + ins_noise(rng));
      vd.push_back(0.3 * std::sin(0.05 * s) + ins_noise(rng));
    }
    for (double t = offset + 5.0; t < offset + 295.0; t += 0.2) {
      const double s = t - offset;
      gt.push_back(t);
      gn.push_back(18.0 * std::cos(w * s) + 3.0 + gps_noise(rng));
      ge.push_back(18.0 * std::sin(w * s) + gps_noise(rng));
      gd.push_back(0.3 * std::sin(0.05 * s) + gps_noise(rng));
    }
    auto fit = FitVelocityTie(it, vn, ve, vd, gt, gn, ge, gd, offset + 0.1, 0.25);
    ASSERT_TRUE(fit) << fit.error().ToString();
    EXPECT_NEAR(fit->clock.offset_s, offset, 0.002) << seed;
    EXPECT_LE(std::abs(fit->clock.offset_s - offset), 3.0 * fit->clock.offset_sigma_s) << seed;
    EXPECT_NEAR(fit->residual_rms_mps, 0.1, 0.02);
  }
}

TEST(FitAirspeedTie, Issue24TiesTheProbeToTheInsThroughTheWindTriangle) {
  // Calm air, a constant wind, airspeed changes: |G - W| of the INS is the probe's airspeed.
  const double offset = 82.5, dt = 0.0025;
  const Eigen::Vector3d wind(3.0, -2.0, 0.0);
  const auto airspeed = [](double t) {
    return 18.0 + 2.0 * std::tanh((t - 80.0) / 2.0) - 1.5 * std::tanh((t - 180.0) / 2.0);
  };
  const auto heading = [](double t) { return 6.283185307179586 * t / 28.0; };
  std::vector<double> x;
  for (double s = 0.0; s < 300.0; s += dt) {
    x.push_back(airspeed(s));  // the probe on its clock: stream time s = reference - offset
  }
  std::vector<double> t, gn, ge, gd;
  for (double r = offset + 2.0; r < offset + 298.0; r += 0.005) {
    const double s = r - offset;
    t.push_back(r);
    gn.push_back(wind.x() + airspeed(s) * std::cos(heading(s)));
    ge.push_back(wind.y() + airspeed(s) * std::sin(heading(s)));
    gd.push_back(0.0);
  }
  auto fit = FitAirspeedTie(0.0, dt, x, t, gn, ge, gd, offset + 0.05, 0.2);
  ASSERT_TRUE(fit) << fit.error().ToString();
  EXPECT_NEAR(fit->clock.offset_s, offset, 0.0005);
  EXPECT_NEAR(fit->scale, 1.0, 1e-3);
}

}  // namespace
}  // namespace probecal::flight
