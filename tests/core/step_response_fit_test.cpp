// The step-response fit of a pressure chain: the second-order model (branches, zeta = 1, large
// zeta), the simulator, the acceptance of the issue (fn and zeta of a simulated transducer
// recovered within 2 %, the delay within 2 % and 4 sigma), plausible uncertainties, the
// errors, and the step-response CSV reader with the bundled synthetic fixture.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "probecal/core/step_response_file.hpp"
#include "probecal/core/step_response_fit.hpp"

namespace probecal {
namespace {

constexpr double kPi = std::numbers::pi;

StepResponseParams Chain(double fn, double zeta, double step = 250.0, double y0 = 0.0) {
  return {y0, step, fn, zeta, 0.002};
}

StepRecord Simulate(const StepResponseParams& p, double rate, double noise, std::uint64_t seed,
                    double duration = 0.2) {
  auto r = SimulateStepResponse(p, rate, duration, 0.02, noise, seed);
  EXPECT_TRUE(r.has_value()) << r.error().ToString();
  return r.value_or(StepRecord{});
}

TEST(StepModel, MatchesTheClosedFormsOfEachBranch) {
  const double fn = 10.0, wn = 2 * kPi * fn;
  for (double x : {1e-4, 0.003, 0.01, 0.05, 0.2}) {
    const double y = wn * x;
    const double zu = 0.35, wd = std::sqrt(1 - zu * zu);
    const double under = 1 - std::exp(-zu * y) * (std::cos(wd * y) + zu / wd * std::sin(wd * y));
    EXPECT_NEAR(UnitStepResponse(x, fn, zu), under, 1e-13) << x;
    EXPECT_NEAR(UnitStepResponse(x, fn, 1.0), 1 - std::exp(-y) * (1 + y), 1e-13) << x;
    const double zo = 2.0, b = std::sqrt(zo * zo - 1), r1 = -(zo - b), r2 = -(zo + b);
    const double over = 1 + (r2 * std::exp(r1 * y) - r1 * std::exp(r2 * y)) / (r1 - r2);
    EXPECT_NEAR(UnitStepResponse(x, fn, zo), over, 1e-13) << x;
  }
  EXPECT_EQ(UnitStepResponse(0.0, fn, 0.5), 0.0);
  EXPECT_EQ(UnitStepResponse(-1.0, fn, 0.5), 0.0);
  // First peak of the underdamped response: 1 + exp(-pi zeta / sqrt(1 - zeta^2)).
  const double z = 0.35, tp = 1.0 / (2 * fn * std::sqrt(1 - z * z));
  EXPECT_NEAR(UnitStepResponse(tp, fn, z), 1 + std::exp(-kPi * z / std::sqrt(1 - z * z)), 1e-13);
}

TEST(StepModel, ContinuousThroughCriticalDampingAndStableForLargeZeta) {
  for (double x : {1e-5, 0.001, 0.004, 0.02, 0.1}) {
    const double at = UnitStepResponse(x, 60.0, 1.0);
    for (double dz : {1e-9, 1e-6, 1e-4}) {
      // ds/dzeta is bounded, so the branches meet: |s(1 + dz) - s(1)| = O(dz).
      EXPECT_NEAR(UnitStepResponse(x, 60.0, 1.0 + dz), at, 2 * dz) << x;
      EXPECT_NEAR(UnitStepResponse(x, 60.0, 1.0 - dz), at, 2 * dz) << x;
    }
  }
  // s(0) = s'(0) = 0: s grows as (wn x)^2 / 2 just after the onset (C1 at the delay).
  EXPECT_NEAR(UnitStepResponse(1e-6, 60.0, 0.7) / std::pow(2 * kPi * 60e-6, 2), 0.5, 1e-3);
  for (double zeta : {5.0, 50.0, 100.0}) {
    for (double x : {1e-3, 1.0, 1e3}) {
      const double s = UnitStepResponse(x, 120.0, zeta);
      EXPECT_TRUE(std::isfinite(s) && s >= 0.0 && s <= 1.0) << zeta << " " << x << " " << s;
    }
  }
}

// The analytic derivatives of the fit's Jacobian: against central differences where those are
// accurate, against the series s = y^2/2 - zeta y^3/3 + ... just after the onset.
TEST(StepModel, DerivativesMatchDifferences) {
  for (double zeta : {0.05, 0.35, 0.7, 0.999999, 1.0, 1.000001, 1.6, 3.0, 20.0}) {
    for (double y : {0.1, 0.3162, 0.317, 1.0, 3.0, 10.0}) {
      const UnitStepTerms t = UnitStepTermsAt(y, zeta);
      const double h = 1e-5 * y, hz = 1e-6 * zeta;
      const double dy = (UnitStepTermsAt(y + h, zeta).s - UnitStepTermsAt(y - h, zeta).s) / (2 * h);
      const double dz =
          (UnitStepTermsAt(y, zeta + hz).s - UnitStepTermsAt(y, zeta - hz).s) / (2 * hz);
      EXPECT_NEAR(t.ds_dy, dy, 1e-8) << zeta << " " << y;
      EXPECT_NEAR(t.ds_dzeta, dz, 1e-8) << zeta << " " << y;
    }
    const double y = 1e-6;
    const UnitStepTerms t = UnitStepTermsAt(y, zeta);
    EXPECT_NEAR(t.ds_dy / (y - zeta * y * y), 1.0, 1e-9) << zeta;
    EXPECT_NEAR(t.ds_dzeta / (-y * y * y / 3), 1.0, 1e-3) << zeta;
  }
  const UnitStepTerms before = UnitStepTermsAt(-0.5, 0.35);
  EXPECT_EQ(before.s + before.ds_dy + before.ds_dzeta, 0.0);
}

TEST(StepModel, Bandwidth) {
  EXPECT_NEAR(Bandwidth3dBHz(60.0, 1.0 / std::sqrt(2.0)), 60.0, 1e-12);
  EXPECT_NEAR(Bandwidth3dBHz(60.0, 1.0), 60.0 * std::sqrt(std::sqrt(2.0) - 1.0), 1e-12);
  EXPECT_GT(Bandwidth3dBHz(60.0, 0.35), 60.0);
}

TEST(StepSimulator, DeterministicWithTheSeed) {
  const auto a = Simulate(Chain(60, 0.35), 5000, 0.5, 7);
  const auto b = Simulate(Chain(60, 0.35), 5000, 0.5, 7);
  const auto c = Simulate(Chain(60, 0.35), 5000, 0.5, 8);
  ASSERT_EQ(a.time_s.size(), 1000u);
  EXPECT_EQ(a.value, b.value);
  EXPECT_NE(a.value, c.value);
  EXPECT_DOUBLE_EQ(a.time_s[10], 10 / 5000.0);
  double sum2 = 0;  // the noise: 100 samples before the step
  for (int k = 0; k < 100; ++k) sum2 += a.value[k] * a.value[k];
  EXPECT_NEAR(std::sqrt(sum2 / 100), 0.5, 0.1);
  EXPECT_FALSE(SimulateStepResponse(Chain(60, 0.35), 0.0, 0.2, 0.02, 0.5, 1));
  EXPECT_FALSE(SimulateStepResponse(Chain(60, -0.1), 5000, 0.2, 0.02, 0.5, 1));
  EXPECT_FALSE(SimulateStepResponse(Chain(60, 0.35), 5000, 0.2, 0.02, -1.0, 1));
}

// Acceptance of the issue: natural frequency and damping of a simulated second-order transducer
// within 2 %, with realistic noise (0.5 Pa on a 250 Pa step), over several seeds. The overdamped
// (120 Hz, 1.6) chain is sampled at 50 kHz: its fast pole (0.47 ms) spans only 2.3 samples at
// 5 kHz, where the fit's (honest) sigma of fn is 1.6 % and 2 % cannot be promised.
TEST(StepResponseFit, RecoversNaturalFrequencyDampingAndDelay) {
  struct Case {
    double fn, zeta, rate, duration;
  };
  for (const Case c : {Case{60, 0.35, 5000, 0.2}, Case{60, 0.7, 5000, 0.2},
                       Case{25, 1.0, 5000, 0.2}, Case{120, 1.6, 50000, 0.08}}) {
    double worst_fn = 0, worst_zeta = 0, worst_delay = 0;
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      const auto fit = FitStepRecord(Simulate(Chain(c.fn, c.zeta), c.rate, 0.5, seed, c.duration));
      ASSERT_TRUE(fit) << fit.error().ToString();
      EXPECT_TRUE(fit->solver.converged) << fit->solver.message;
      const double efn = fit->params.natural_frequency_hz / c.fn - 1;
      const double ez = fit->params.damping_ratio / c.zeta - 1;
      const double ed = fit->params.delay_s - 0.002;
      EXPECT_LT(std::abs(efn), 0.02) << c.fn << " " << c.zeta << " seed " << seed;
      EXPECT_LT(std::abs(ez), 0.02) << c.fn << " " << c.zeta << " seed " << seed;
      EXPECT_LT(std::abs(ed), 0.02 * 0.002) << c.fn << " " << c.zeta << " seed " << seed;
      EXPECT_LT(std::abs(ed), 4 * fit->sigma.delay_s) << c.fn << " " << c.zeta << " seed " << seed;
      EXPECT_NEAR(fit->params.step, 250.0, 0.5);
      EXPECT_NEAR(fit->rms_residual, 0.5, 0.05);
      EXPECT_TRUE(fit->warnings.empty()) << fit->warnings.front();
      worst_fn = std::max(worst_fn, std::abs(efn));
      worst_zeta = std::max(worst_zeta, std::abs(ez));
      worst_delay = std::max(worst_delay, std::abs(ed));
    }
    std::printf(
        "  fn %5.1f Hz zeta %.2f at %5.0f Hz: worst |error| fn %.3f %%, zeta %.3f %%, "
        "delay %.2f us (10 seeds)\n",
        c.fn, c.zeta, c.rate, 100 * worst_fn, 100 * worst_zeta, 1e6 * worst_delay);
  }
}

// The same overdamped chain at 5 kHz: not within 2 % every time, but within its own uncertainty.
TEST(StepResponseFit, OverdampedAtFiveKilohertzIsWithinItsUncertainty) {
  double worst = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const auto fit = FitStepRecord(Simulate(Chain(120, 1.6), 5000, 0.5, seed));
    ASSERT_TRUE(fit) << fit.error().ToString();
    EXPECT_TRUE(fit->solver.converged);
    const double sigma = fit->sigma.natural_frequency_hz;
    EXPECT_GT(sigma / 120, 0.005);
    EXPECT_LT(sigma / 120, 0.03);
    EXPECT_LT(std::abs(fit->params.natural_frequency_hz - 120) / sigma, 3.5) << seed;
    EXPECT_LT(std::abs(fit->params.damping_ratio - 1.6) / fit->sigma.damping_ratio, 3.5) << seed;
    worst = std::max(worst, std::abs(fit->params.natural_frequency_hz / 120 - 1));
  }
  std::printf("  fn 120.0 Hz zeta 1.60 at  5000 Hz: worst |error| fn %.3f %% (10 seeds)\n",
              100 * worst);
}

TEST(StepResponseFit, ExactOnNoiseFreeDataAndForFallingSteps) {
  const auto fit = FitStepRecord(Simulate(Chain(60, 0.35), 5000, 0.0, 1));
  ASSERT_TRUE(fit) << fit.error().ToString();
  EXPECT_NEAR(fit->params.natural_frequency_hz, 60.0, 1e-6);
  EXPECT_NEAR(fit->params.damping_ratio, 0.35, 1e-8);
  EXPECT_NEAR(fit->params.delay_s, 0.002, 1e-9);
  // An absolute-pressure transducer seeing a falling step, the input step at t = 0.02 s.
  const auto fall = Simulate(Chain(40, 0.5, -250.0, 101325.0), 5000, 0.5, 3);
  std::vector<double> t = fall.time_s;
  StepFitOptions o;
  o.step_time_s = 0.02;
  o.nominal_step = -250.0;
  const auto f = FitStepResponse(t, fall.value, o);
  ASSERT_TRUE(f) << f.error().ToString();
  EXPECT_NEAR(f->params.natural_frequency_hz, 40.0, 0.8);
  EXPECT_NEAR(f->params.damping_ratio, 0.5, 0.01);
  EXPECT_NEAR(f->params.delay_s, 0.002, 5e-5);
  EXPECT_NEAR(f->params.initial_level, 101325.0, 0.2);
  EXPECT_NEAR(f->response.gain, 1.0, 0.005);
  EXPECT_NEAR(f->response.bandwidth_hz, Bandwidth3dBHz(40.0, 0.5), 1.0);
}

// The covariance is plausible: over 40 seeds the truth lies within 3 sigma (allowing two misses
// among the 120 z-scores of a case; 0.3 expected) and the z-scores have an rms near 1.
TEST(StepResponseFit, UncertaintyCoversTheTruth) {
  for (const auto& [fn, zeta] : {std::pair{60.0, 0.35}, std::pair{25.0, 1.0}}) {
    int misses = 0;
    double sum2 = 0;
    for (std::uint64_t seed = 100; seed < 140; ++seed) {
      const auto fit = FitStepRecord(Simulate(Chain(fn, zeta), 5000, 0.5, seed));
      ASSERT_TRUE(fit) << fit.error().ToString();
      const double z[] = {(fit->params.natural_frequency_hz - fn) / fit->sigma.natural_frequency_hz,
                          (fit->params.damping_ratio - zeta) / fit->sigma.damping_ratio,
                          (fit->params.delay_s - 0.002) / fit->sigma.delay_s};
      for (double v : z) {
        ASSERT_TRUE(std::isfinite(v));
        misses += std::abs(v) > 3.0;
        sum2 += v * v;
      }
      EXPECT_EQ(fit->response.natural_frequency_sigma_hz, fit->sigma.natural_frequency_hz);
    }
    EXPECT_LE(misses, 2) << fn << " " << zeta;
    const double rms = std::sqrt(sum2 / 120);
    EXPECT_GT(rms, 0.75) << fn << " " << zeta;
    EXPECT_LT(rms, 1.3) << fn << " " << zeta;
  }
}

// A chain whose fast pole the record cannot resolve is flagged, not reported as precise.
TEST(StepResponseFit, UnresolvedChainIsFlaggedOrHonest) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const auto fit = FitStepRecord(Simulate(Chain(120, 1.6), 5000, 5.0, seed));
    ASSERT_TRUE(fit) << fit.error().ToString();
    if (!fit->solver.converged) {
      EXPECT_FALSE(fit->warnings.empty());
      continue;
    }
    EXPECT_LT(std::abs(fit->params.natural_frequency_hz - 120) / fit->sigma.natural_frequency_hz,
              4.0)
        << seed;
  }
}

TEST(StepResponseFit, Errors) {
  auto message = [](const Result<StepResponseFit>& r) {
    return r ? std::string("(no error)") : r.error().message;
  };
  StepRecord flat = Simulate(Chain(60, 0.35, 0.0), 5000, 0.5, 1);
  auto r = FitStepRecord(flat);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(message(r).find("no detectable step"), std::string::npos) << message(r);

  StepRecord good = Simulate(Chain(60, 0.35), 5000, 0.5, 1);
  StepRecord shorter = good;
  shorter.time_s.resize(20);
  shorter.value.resize(20);
  EXPECT_NE(message(FitStepRecord(shorter)).find("too few samples: 20"), std::string::npos);

  StepRecord nan = good;
  nan.value[500] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(FitStepRecord(nan)).find("sample 501: value is not a finite"),
            std::string::npos)
      << message(FitStepRecord(nan));

  StepRecord backwards = good;
  std::swap(backwards.time_s[300], backwards.time_s[301]);
  EXPECT_NE(message(FitStepRecord(backwards)).find("not strictly increasing at sample 302"),
            std::string::npos);

  StepRecord late = good;  // starts after the response has risen
  late.time_s.erase(late.time_s.begin(), late.time_s.begin() + 120);
  late.value.erase(late.value.begin(), late.value.begin() + 120);
  auto no_pre = FitStepRecord(late);
  ASSERT_FALSE(no_pre);
  EXPECT_EQ(no_pre.error().code, ErrorCode::kInvalidArgument);

  StepFitOptions o;
  o.max_iterations = 0;
  EXPECT_FALSE(o.Validate());
  o = {};
  o.min_step_to_noise = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(FitStepRecord(good, o));
  EXPECT_TRUE(StepFitOptions{}.Validate());
}

TEST(StepResponseFile, ReadsColumnsUnitsAndComments) {
  const std::string csv =
      "# a step test\r\n"
      "sample;t [ms];P1[Pa];P2[kPa];note\r\n"
      "\r\n"
      "1;-1.0;0.5;0.0010;a\r\n"
      "2;0.0;0.25;0.0020;b\r\n"
      "# comment between rows\r\n"
      "3;1.5;100;0.2500;c\r\n";
  auto r = ParseStepResponseCsv(csv, "s.csv", "p2");
  ASSERT_TRUE(r) << r.error().ToString();
  EXPECT_EQ(r->column, "P2[kPa]");
  EXPECT_EQ(r->time_s, (std::vector<double>{-1e-3, 0.0, 1.5e-3}));
  EXPECT_NEAR(r->value[2], 250.0, 1e-9);
  auto p1 = ParseStepResponseCsv(csv, "s.csv", "P1[Pa]");
  ASSERT_TRUE(p1);
  EXPECT_EQ(p1->value[1], 0.25);

  auto several = ParseStepResponseCsv(csv, "s.csv");
  ASSERT_FALSE(several);
  EXPECT_EQ(several.error().ToString(),
            "s.csv:2: 2 pressure columns (P1[Pa], P2[kPa]): choose one with --column NAME");
  EXPECT_EQ(ParseStepResponseCsv(csv, "s.csv", "P9").error().ToString(),
            "s.csv:2: no pressure column 'P9' (found: P1[Pa], P2[kPa])");
}

TEST(StepResponseFile, ErrorsNameFileAndLine) {
  auto err = [](const std::string& csv) {
    auto r = ParseStepResponseCsv(csv, "f.csv");
    return r ? std::string("(parsed)") : r.error().ToString();
  };
  EXPECT_EQ(err(""), "f.csv: empty file (no header line)");
  EXPECT_EQ(err("p[Pa]\n1\n"), "f.csv:1: no time column (time[s] or t[s]) in the header");
  EXPECT_EQ(err("time,p[Pa]\n"),
            "f.csv:1: time column 'time' needs the unit s or ms, e.g. time[s]");
  EXPECT_EQ(err("time[s],p\n0,1\n"),
            "f.csv:1: no pressure column with a unit (e.g. p[Pa], P1[kPa]) in the header");
  EXPECT_EQ(err("time[s],p[Pa]\n0,1\n0.1,nan\n"),
            "f.csv:3: column 'p[Pa]': 'nan' is not a finite number");
  EXPECT_EQ(err("time[s],p[Pa]\n0,1\n0.1,x\n"),
            "f.csv:3: column 'p[Pa]': 'x' is not a finite number");
  EXPECT_EQ(err("time[s],p[Pa]\n0,1\n0.1\n"),
            "f.csv:3: expected 2 fields, found 1 (truncated row?)");
  EXPECT_EQ(err("time[s],p[Pa]\n0,1\n0.2,1\n0.1,1\n"),
            "f.csv:4: time 0.1 is not after the previous row's: time must increase strictly");
  EXPECT_EQ(err("time[s],p[Pa]\n"), "f.csv:1: no data rows after the header");
  auto missing = ReadStepResponseFile("/nonexistent/step.csv");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().ToString().find("/nonexistent/step.csv"), std::string::npos);
}

TEST(StepResponseFile, WritesWhatItReads) {
  StepRecord rec = Simulate(Chain(60, 0.35), 5000, 0.5, 2);
  const std::string csv = FormatStepResponseCsv(rec, "line one\nline two");
  EXPECT_EQ(csv.rfind("# line one\n# line two\ntime[s],p[Pa]\n-0.02,", 0), 0u) << csv.substr(0, 80);
  auto back = ParseStepResponseCsv(csv, "w.csv");
  ASSERT_TRUE(back) << back.error().ToString();
  ASSERT_EQ(back->time_s.size(), rec.time_s.size());
  for (std::size_t k = 0; k < rec.time_s.size(); k += 97) {
    EXPECT_NEAR(back->time_s[k], rec.time_s[k] - 0.02, 1e-12);
    EXPECT_NEAR(back->value[k], rec.value[k], 5e-5);
  }
  // The file's t = 0 is the input step: the same delay comes back.
  auto fit = FitStepRecord(*back);
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->params.delay_s, 0.002, 5e-5);
  EXPECT_EQ(fit->response.source, "w.csv");
  EXPECT_EQ(fit->response.column, "p[Pa]");
}

// The bundled synthetic fixture (tests/data/step-response/LICENSE.md): fn 60 Hz, zeta 0.35,
// delay 2 ms, 250 Pa step, 0.5 Pa noise, 5 kHz.
TEST(StepResponseFile, BundledFixtureFits) {
  const std::string path =
      std::string(PROBECAL_TEST_DATA_DIR) + "/step-response/simulated-fn60-zeta0.35.csv";
  auto rec = ReadStepResponseFile(path);
  ASSERT_TRUE(rec) << rec.error().ToString();
  auto fit = FitStepRecord(*rec);
  ASSERT_TRUE(fit) << fit.error().ToString();
  EXPECT_TRUE(fit->solver.converged);
  EXPECT_NEAR(fit->response.natural_frequency_hz, 60.0, 0.02 * 60.0);
  EXPECT_NEAR(fit->response.damping_ratio, 0.35, 0.02 * 0.35);
  EXPECT_NEAR(fit->response.delay_s, 0.002, 0.25 / 5000);
  EXPECT_EQ(fit->response.samples, 1000);
  EXPECT_EQ(fit->response.source, path);
}

}  // namespace
}  // namespace probecal
