#include "probecal/core/validation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace probecal {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(ErrorStats, KnownErrors) {
  const std::vector<double> e = {1.0, -2.0, 3.0, -4.0};
  const ErrorStats s = ErrorStats::FromErrors(e);
  EXPECT_EQ(s.n, 4u);
  EXPECT_EQ(s.invalid, 0u);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(30.0 / 4.0));
  EXPECT_DOUBLE_EQ(s.max_abs, 4.0);
  EXPECT_NEAR(s.p95_abs, 3.85, 1e-12);  // type 7 over |e| = {1, 2, 3, 4}
  EXPECT_DOUBLE_EQ(s.bias, -0.5);
}

TEST(ErrorStats, NonFiniteCountsAsInvalid) {
  const std::vector<double> e = {kNaN, 0.5, std::numeric_limits<double>::infinity(), 1.5, kNaN};
  const ErrorStats s = ErrorStats::FromErrors(e);
  EXPECT_EQ(s.n, 2u);
  EXPECT_EQ(s.invalid, 3u);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(1.25));
  EXPECT_DOUBLE_EQ(s.max_abs, 1.5);
  EXPECT_DOUBLE_EQ(s.bias, 1.0);  // over the finite errors only
  EXPECT_NEAR(s.p95_abs, 0.5 + 0.95 * 1.0, 1e-12);
  const ErrorStats none = ErrorStats::FromErrors(std::vector<double>{});
  EXPECT_EQ(none.n, 0u);
  EXPECT_TRUE(std::isnan(none.rmse));
  const ErrorStats all_nan = ErrorStats::FromErrors(std::vector<double>{kNaN, kNaN});
  EXPECT_EQ(all_nan.invalid, 2u);
  EXPECT_TRUE(std::isnan(all_nan.rmse) && std::isnan(all_nan.max_abs) &&
              std::isnan(all_nan.p95_abs) && std::isnan(all_nan.bias));
}

struct Fixture {
  std::vector<double> alpha, beta, q;
  FlowSolution estimate;
  [[nodiscard]] ValidationTruth Truth() const { return {alpha, beta, q}; }
};

// Four points in three 5-deg bins; errors chosen by hand.
Fixture FourPoints() {
  Fixture f;
  f.alpha = {1.0, 2.0, 6.0, -1.0};
  f.beta = {1.0, 3.0, 1.0, 1.0};
  f.q = {100.0, 200.0, 400.0, 100.0};
  f.estimate.Resize(4);
  const double da[] = {0.1, -0.3, 0.5, kNaN};
  const double db[] = {0.0, 0.4, -0.2, 0.1};
  const double q_est[] = {101.0, 198.0, 400.0, 100.0};
  for (std::size_t i = 0; i < 4; ++i) {
    f.estimate.alpha_deg[i] = f.alpha[i] + da[i];
    f.estimate.beta_deg[i] = f.beta[i] + db[i];
    f.estimate.dynamic_pressure[i] = q_est[i];
  }
  return f;
}

TEST(ValidationReport, StatisticsPerOutput) {
  const Fixture f = FourPoints();
  const ValidationReport r = BuildValidationReport(f.Truth(), f.estimate);
  EXPECT_EQ(r.n_points, 4u);
  EXPECT_EQ(r.alpha_deg.n, 3u);
  EXPECT_EQ(r.alpha_deg.invalid, 1u);
  EXPECT_NEAR(r.alpha_deg.rmse, std::sqrt((0.01 + 0.09 + 0.25) / 3.0), 1e-12);
  EXPECT_NEAR(r.alpha_deg.max_abs, 0.5, 1e-12);
  EXPECT_NEAR(r.alpha_deg.bias, 0.1, 1e-12);
  EXPECT_NEAR(r.beta_deg.max_abs, 0.4, 1e-12);
  EXPECT_NEAR(r.beta_deg.bias, 0.3 / 4.0, 1e-12);
  EXPECT_EQ(r.beta_deg.invalid, 0u);
  // q_rel = q_est / q_ref - 1 = {0.01, -0.01, 0, 0}.
  EXPECT_NEAR(r.q_rel.rmse, std::sqrt(0.0002 / 4.0), 1e-12);
  EXPECT_NEAR(r.q_rel.max_abs, 0.01, 1e-12);
  EXPECT_NEAR(r.q_rel.bias, 0.0, 1e-12);
}

TEST(ValidationReport, BinsAscendingAlphaThenBeta) {
  const Fixture f = FourPoints();
  const ValidationReport r = BuildValidationReport(f.Truth(), f.estimate, 5.0);
  EXPECT_DOUBLE_EQ(r.bin_width_deg, 5.0);
  ASSERT_EQ(r.bins.size(), 3u);
  // alpha -1 -> [-5, 0); alpha 1 and 2 -> [0, 5); alpha 6 -> [5, 10). All beta in [0, 5).
  EXPECT_DOUBLE_EQ(r.bins[0].alpha_lo_deg, -5.0);
  EXPECT_DOUBLE_EQ(r.bins[0].alpha_hi_deg, 0.0);
  EXPECT_EQ(r.bins[0].alpha_deg.invalid, 1u);
  EXPECT_EQ(r.bins[0].beta_deg.n, 1u);
  EXPECT_DOUBLE_EQ(r.bins[1].alpha_lo_deg, 0.0);
  EXPECT_DOUBLE_EQ(r.bins[1].beta_lo_deg, 0.0);
  EXPECT_DOUBLE_EQ(r.bins[1].beta_hi_deg, 5.0);
  EXPECT_EQ(r.bins[1].alpha_deg.n, 2u);
  EXPECT_NEAR(r.bins[1].alpha_deg.max_abs, 0.3, 1e-12);
  EXPECT_NEAR(r.bins[1].q_rel.rmse, 0.01, 1e-12);
  EXPECT_DOUBLE_EQ(r.bins[2].alpha_lo_deg, 5.0);
  EXPECT_NEAR(r.bins[2].beta_deg.bias, -0.2, 1e-12);
}

TEST(ValidationReport, BinsSplitByBetaWithinOneAlphaBin) {
  Fixture f = FourPoints();
  f.beta = {-3.0, 3.0, 1.0, 1.0};
  const ValidationReport r = BuildValidationReport(f.Truth(), f.estimate, 5.0);
  ASSERT_EQ(r.bins.size(), 4u);
  EXPECT_DOUBLE_EQ(r.bins[1].alpha_lo_deg, 0.0);
  EXPECT_DOUBLE_EQ(r.bins[1].beta_lo_deg, -5.0);
  EXPECT_DOUBLE_EQ(r.bins[2].alpha_lo_deg, 0.0);
  EXPECT_DOUBLE_EQ(r.bins[2].beta_lo_deg, 0.0);
  // A non-positive width gives the totals without bins.
  EXPECT_TRUE(BuildValidationReport(f.Truth(), f.estimate, 0.0).bins.empty());
}

TEST(AcceptanceGate, Parse) {
  auto g = AcceptanceGate::Parse("alpha_rmse=0.1,beta_rmse=0.2,q_rel_rmse=0.005");
  ASSERT_TRUE(g.has_value()) << g.error().message;
  EXPECT_EQ(g->alpha_rmse_deg, 0.1);
  EXPECT_EQ(g->beta_rmse_deg, 0.2);
  EXPECT_EQ(g->q_rel_rmse, 0.005);
  EXPECT_FALSE(g->alpha_max_deg.has_value());
  EXPECT_FALSE(g->empty());
  auto all = AcceptanceGate::Parse("alpha_max=1,beta_max=2,q_rel_max=0.01,max_invalid=3,");
  ASSERT_TRUE(all.has_value()) << all.error().message;
  EXPECT_EQ(all->alpha_max_deg, 1.0);
  EXPECT_EQ(all->beta_max_deg, 2.0);
  EXPECT_EQ(all->q_rel_max, 0.01);
  EXPECT_EQ(all->max_invalid, 3u);
  auto empty = AcceptanceGate::Parse("");
  ASSERT_TRUE(empty.has_value());
  EXPECT_TRUE(empty->empty());
  for (const char* bad :
       {"alpha_rmse", "alpha_rmse=", "alpha_rmse=abc", "alpha_rmse=-1", "alpha_rmse=0.1x",
        "gamma_rmse=1", "alpha_rmse=nan", "alpha_rmse=0.1;beta_rmse=0.1"}) {
    auto rejected = AcceptanceGate::Parse(bad);
    ASSERT_FALSE(rejected.has_value()) << bad;
    EXPECT_EQ(rejected.error().code, ErrorCode::kInvalidArgument);
  }
  auto unknown = AcceptanceGate::Parse("gamma_rmse=1");
  EXPECT_NE(unknown.error().message.find("gamma_rmse"), std::string::npos);
}

TEST(AcceptanceGate, MaxInvalidMustBeACount) {
  // Regression: values beyond size_t ("1e30", "inf") were cast to std::size_t (undefined
  // behaviour) and fractions were truncated.
  for (const char* bad : {"max_invalid=1e30", "max_invalid=inf", "max_invalid=2.7"}) {
    EXPECT_FALSE(AcceptanceGate::Parse(bad).has_value()) << bad;
  }
  auto zero = AcceptanceGate::Parse("max_invalid=0");
  ASSERT_TRUE(zero.has_value());
  EXPECT_EQ(zero->max_invalid, 0u);
}

TEST(EvaluateGate, PassAndFail) {
  const Fixture f = FourPoints();
  const ValidationReport r = BuildValidationReport(f.Truth(), f.estimate);
  auto loose = AcceptanceGate::Parse("alpha_rmse=0.4,beta_max=0.5,q_rel_max=0.02,max_invalid=1");
  ASSERT_TRUE(loose.has_value());
  const GateVerdict pass = EvaluateGate(*loose, r);
  EXPECT_TRUE(pass.passed);
  EXPECT_TRUE(pass.failures.empty());

  auto tight = AcceptanceGate::Parse("alpha_max=0.45,beta_rmse=0.5,max_invalid=0");
  ASSERT_TRUE(tight.has_value());
  const GateVerdict fail = EvaluateGate(*tight, r);
  EXPECT_FALSE(fail.passed);
  EXPECT_EQ(fail.failures.size(), 2u);  // alpha max 0.5 > 0.45 and 1 invalid > 0
  EXPECT_TRUE(EvaluateGate(AcceptanceGate{}, r).passed);
}

TEST(EvaluateGate, NaNFailsALimit) {
  Fixture f = FourPoints();
  for (double& b : f.estimate.beta_deg) b = kNaN;
  const ValidationReport r = BuildValidationReport(f.Truth(), f.estimate);
  ASSERT_TRUE(std::isnan(r.beta_deg.rmse));
  AcceptanceGate gate;
  gate.beta_rmse_deg = 1e9;
  const GateVerdict v = EvaluateGate(gate, r);
  EXPECT_FALSE(v.passed);
  ASSERT_EQ(v.failures.size(), 1u);
  EXPECT_NE(v.failures[0].find("beta"), std::string::npos);
}

}  // namespace
}  // namespace probecal
