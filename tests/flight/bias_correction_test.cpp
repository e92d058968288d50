// Issue 6 acceptance 1, 2 and 6 on a laminar orbit with paper 000's biases (sensor noise on):
// the staged (default) and the joint method recover dtheta and dgamma within 0.15 deg, zeta
// within 0.2 %, dt within 5 ms, and name dphi as not determined on the orbit (issue 24), and the
// corrected wind is within 0.1 m/s RMSE of the truth; the paper's literal order is run and its
// result recorded; bad segments and options are errors.
#include <gtest/gtest.h>

#include <cstdio>

#include "bias_test_flight.hpp"
#include "probecal/core/bias/bias_correction.hpp"

namespace probecal::bias {
namespace {

const bias_test::BiasedFlight& Orbit() {
  static const bias_test::BiasedFlight f =
      bias_test::SimulateAligned(bias_test::LaminarOrbit(330.0, 21), "laminar");
  return f;
}

void Print(const char* what, const BiasCorrectionSummary& s, double rmse) {
  const auto& p = s.parameters;
  std::printf(
      "%s: dtheta %.3f dphi %.3f dgamma %.3f zeta %.5f dt %.4f | objective %.4g -> %.4g, "
      "|<W>| %.3f -> %.3f, %d evaluations, %.2f s, wind RMSE %.3f m/s\n",
      what, p.delta_theta_deg, p.delta_phi_deg, p.delta_gamma_deg, p.zeta, p.delta_t_s,
      s.objective_before, s.objective_after, s.mean_w_before, s.mean_w_after, s.iterations,
      s.elapsed_s, rmse);
  if (s.sigma) {
    std::printf("  sigma: %.3f %.3f %.3f %.5f %.4f\n", (*s.sigma)[0], (*s.sigma)[1], (*s.sigma)[2],
                (*s.sigma)[3], (*s.sigma)[4]);
  }
  for (const auto& st : s.stages) {
    std::printf("  stage %-20s %-45s %4d evaluations: %.5g -> %.5g\n", st.name.c_str(),
                st.objective.c_str(), st.evaluations, st.before, st.after);
  }
  for (const auto& w : s.warnings) std::printf("  warning: %s\n", w.c_str());
  for (const auto& n : s.notes) std::printf("  note: %s\n", n.c_str());
}

void ExpectRecovered(const BiasCorrectionSummary& s, const sim::BiasOptions& truth) {
  const auto& p = s.parameters;
  EXPECT_NEAR(p.delta_theta_deg, truth.dtheta_deg, 0.15);
  EXPECT_NEAR(p.delta_gamma_deg, truth.dgamma_deg, 0.15);
  EXPECT_NEAR(p.zeta, truth.zeta, 0.002 * truth.zeta);
  EXPECT_NEAR(p.delta_t_s, truth.dt_s, 0.005);
}

TEST(BiasCorrection, StagedRecoversPaperBiasesOnALaminarOrbit) {
  const auto& f = Orbit();
  ASSERT_TRUE(f.ok);
  BiasCorrectionOptions o;
  auto s = EstimateBiases(f.config, f.aligned, f.calibration, o);
  ASSERT_TRUE(s) << s.error().ToString();
  const double before = bias_test::WindRmse(f, {});
  const double after = bias_test::WindRmse(f, s->parameters);
  Print("staged", *s, after);
  std::printf("uncorrected wind RMSE %.3f m/s\n", before);
  ExpectRecovered(*s, f.truth.biases);
  EXPECT_LE(after, 0.1);
  EXPECT_GT(before, 5.0 * after);
  EXPECT_LT(s->objective_after, 0.01 * s->objective_before);
  EXPECT_EQ(s->method, "staged");
  EXPECT_FALSE(s->segment.reason.empty());
  EXPECT_GE(s->segment.direction_changes, 4);
}

TEST(BiasCorrection, JointAgreesAndReportsUncertaintiesThatCoverTheErrors) {
  const auto& f = Orbit();
  ASSERT_TRUE(f.ok);
  BiasCorrectionOptions o;
  o.method = BiasMethod::kJoint;
  auto s = EstimateBiases(f.config, f.aligned, f.calibration, o);
  ASSERT_TRUE(s) << s.error().ToString();
  const double after = bias_test::WindRmse(f, s->parameters);
  Print("joint", *s, after);
  ExpectRecovered(*s, f.truth.biases);
  EXPECT_LE(after, 0.1);
  ASSERT_TRUE(s->sigma.has_value());
  // Issue 24: on an orbit dphi is not determined (it acts like dgamma * alpha): held at 0 and
  // named, not tied to a prior whose sigma would read as an estimate; the others' uncertainty
  // includes what dphi may be, and covers their errors.
  EXPECT_FALSE(s->decisions[kDeltaPhi].applied);
  EXPECT_NE(s->decisions[kDeltaPhi].reason.find("not determined"), std::string::npos);
  EXPECT_EQ(s->parameters.delta_phi_deg, 0.0);
  const auto u = Uncertainty(*s);
  const auto x = ToArray(s->parameters);
  const double truth[] = {f.truth.biases.dtheta_deg, f.truth.biases.dphi_deg,
                          f.truth.biases.dgamma_deg, f.truth.biases.zeta, f.truth.biases.dt_s};
  for (int k : {kDeltaTheta, kDeltaGamma, kDeltaT}) {
    EXPECT_TRUE(s->decisions[k].applied) << k;
    EXPECT_GT((*s->sigma)[k], 0.0) << k;
    EXPECT_LE(std::abs(x[k] - truth[k]), 2.0 * u[k]) << k;
  }
}

TEST(BiasCorrection, PaperLiteralOrderIsRunAndRecorded) {
  // Issue 6 acceptance 2: the literal order may run away in dt (it did in the NumPy study);
  // the test records what it finds rather than requiring success.
  const auto& f = Orbit();
  ASSERT_TRUE(f.ok);
  BiasCorrectionOptions o;
  o.method = BiasMethod::kPaperLiteral;
  auto s = EstimateBiases(f.config, f.aligned, f.calibration, o);
  ASSERT_TRUE(s) << s.error().ToString();
  Print("paper order", *s, bias_test::WindRmse(f, s->parameters));
  // Two rounds of three stages, then the significance gate's literal rounds without what the
  // segment does not determine.
  ASSERT_GE(s->stages.size(), 6u);
  EXPECT_EQ(s->stages[0].name, "dt");
  EXPECT_EQ(s->stages[1].name, "dtheta");
}

TEST(BiasCorrection, BadSegmentsAndOptionsAreErrors) {
  const auto& f = Orbit();
  ASSERT_TRUE(f.ok);
  BiasCorrectionOptions o;
  o.segment_s = std::array<double, 2>{100.0, 130.0};
  auto short_segment = EstimateBiases(f.config, f.aligned, f.calibration, o);
  ASSERT_FALSE(short_segment);
  EXPECT_NE(short_segment.error().message.find("shorter"), std::string::npos);
  o.segment_s = std::array<double, 2>{5000.0, 6000.0};
  EXPECT_FALSE(EstimateBiases(f.config, f.aligned, f.calibration, o));
  BiasCorrectionOptions bad;
  bad.zeta_min = 1.1;
  EXPECT_FALSE(bad.Validate());
  bad = {};
  bad.max_phi_deg = 20.0;
  EXPECT_FALSE(bad.Validate());
  EXPECT_FALSE(ParseBiasMethod("simplex"));
  EXPECT_TRUE(ParseBiasObjective("variance"));
}

// Issue 6 acceptance 6: NaN-ridden input is an error naming the cause; a parameter stopped at
// its bound and too few direction changes are warnings in the summary, never a silent number.
TEST(BiasCorrection, NaNsAreAnErrorBoundsAndFewTurnsAreWarnings) {
  const auto& f = Orbit();
  ASSERT_TRUE(f.ok);
  auto broken = f.aligned;
  for (std::size_t i = 0; i < broken.size(); i += 3) broken.yaw_deg[i] = std::nan("");
  auto nan = EstimateBiases(f.config, broken, f.calibration, {});
  ASSERT_FALSE(nan);
  EXPECT_NE(nan.error().message.find("valid wind"), std::string::npos) << nan.error().message;

  BiasCorrectionOptions o;
  o.zeta_max = 1.05;  // the truth is 1.07
  o.min_direction_changes = 1000;
  o.rounds = 1;
  auto s = EstimateBiases(f.config, f.aligned, f.calibration, o);
  ASSERT_TRUE(s) << s.error().ToString();
  const auto has = [&](const char* text) {
    for (const auto& w : s->warnings) {
      if (w.find(text) != std::string::npos) return true;
    }
    return false;
  };
  EXPECT_TRUE(has("zeta ended at its bound")) << ::testing::PrintToString(s->warnings);
  EXPECT_TRUE(has("direction changes")) << ::testing::PrintToString(s->warnings);
}

}  // namespace
}  // namespace probecal::bias
