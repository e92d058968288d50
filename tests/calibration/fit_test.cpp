// Fit orchestration on the real Aeroprobe 16328 fixtures (issue #2, acceptance 1 and 3).
#include "probecal/calibration/fit.hpp"

#include <gtest/gtest.h>

#include <string>

#include "probecal/calibration/survey.hpp"

namespace probecal::calibration {
namespace {

const std::string kDir = std::string(PROBECAL_TEST_DATA_DIR) + "/calibration/aeroprobe-nasa-16328";

std::string FileOf(int probe, int mach_x1000) {
  const std::string s = "16328-" + std::to_string(probe);
  char m[8];
  std::snprintf(m, sizeof m, "M%03d", mach_x1000);
  return kDir + "/" + s + "/" + s + "_" + m + ".csv";
}

SpeedData Load(int probe, int mach, ProbeDescription* probe_out = nullptr) {
  auto pcf = ReadPcfFile(FileOf(probe, mach));
  EXPECT_TRUE(pcf) << pcf.error().ToString();
  const ProbeDescription p = ProbeFromPcf(*pcf);
  if (probe_out) *probe_out = p;
  return SpeedDataFromPcf(*pcf, p.ports);
}

TEST(Fit, OneRealFileMeetsTheFleetLimits) {
  ProbeDescription probe;
  const SpeedData d = Load(1, 100, &probe);
  auto fit = FitProbeCalibration(probe, {d}, FitOptions{});
  ASSERT_TRUE(fit) << fit.error().ToString();
  EXPECT_EQ(fit->n_fit, 490U);
  EXPECT_EQ(fit->n_validation, 95U);
  EXPECT_EQ(fit->validation.alpha_deg.n, 95U);
  EXPECT_LT(fit->validation.alpha_deg.rmse, 0.035);
  EXPECT_LT(fit->validation.beta_deg.rmse, 0.035);
  EXPECT_LT(fit->validation.q_rel.rmse, 0.0035);
  for (int order : fit->speeds[0].orders) {
    EXPECT_GE(order, 1);
    EXPECT_LE(order, 8);
  }
  EXPECT_TRUE(fit->gate.passed);
}

// The issue quotes a plain order-5 polynomial's worst file: 16328-2 M 0.20 with 0.185 deg in beta.
// Reproducing it pins our conventions (angles, q reference, validation set) to the issue's.
TEST(Fit, PlainOrderFiveReproducesTheQuotedWorstFile) {
  ProbeDescription probe;
  const SpeedData d = Load(2, 200, &probe);
  FitOptions o;
  o.method = SurfaceMethod::kPolynomial;
  o.order = 5;
  auto fit = FitProbeCalibration(probe, {d}, o);
  ASSERT_TRUE(fit) << fit.error().ToString();
  EXPECT_NEAR(fit->validation.beta_deg.rmse, 0.185, 0.001);
}

TEST(Fit, LocalMethodAndWideCoefficients) {
  ProbeDescription probe;
  const SpeedData d = Load(3, 150, &probe);
  FitOptions local;
  local.method = SurfaceMethod::kLocal;
  auto a = FitProbeCalibration(probe, {d}, local);
  ASSERT_TRUE(a) << a.error().ToString();
  EXPECT_LT(a->validation.alpha_deg.rmse, 0.05);
  EXPECT_LT(a->validation.beta_deg.rmse, 0.05);
  FitOptions wide;
  wide.coefficients = CoefficientDefinition::kWideAngle;
  auto b = FitProbeCalibration(probe, {d}, wide);
  ASSERT_TRUE(b) << b.error().ToString();
  EXPECT_LT(b->validation.alpha_deg.rmse, 0.05);
  EXPECT_LT(b->validation.beta_deg.rmse, 0.05);
  EXPECT_LT(b->validation.q_rel.rmse, 0.005);
}

TEST(Fit, DeterministicAndCancellable) {
  ProbeDescription probe;
  const SpeedData d = Load(4, 50, &probe);
  auto a = FitProbeCalibration(probe, {d}, FitOptions{});
  auto b = FitProbeCalibration(probe, {d}, FitOptions{});
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->validation.alpha_deg.rmse, b->validation.alpha_deg.rmse);
  EXPECT_EQ(a->calibration.speeds[0].surfaces[0].coefficients,
            b->calibration.speeds[0].surfaces[0].coefficients);
  int calls = 0;
  auto c = FitProbeCalibration(probe, {d}, FitOptions{},
                               [&](double, std::string_view) { return ++calls < 1; });
  ASSERT_FALSE(c);
  EXPECT_EQ(c.error().code, ErrorCode::kCancelled);
}

TEST(Fit, InvalidOptionsAreRefused) {
  ProbeDescription probe;
  const SpeedData d = Load(5, 100, &probe);
  FitOptions o;
  o.method = SurfaceMethod::kPolynomial;
  o.order = 9;
  EXPECT_FALSE(FitProbeCalibration(probe, {d}, o));
  o.order = 4;
  o.method = SurfaceMethod::kLocal;  // local degree is 1..3
  EXPECT_FALSE(FitProbeCalibration(probe, {d}, o));
  FitOptions none;
  EXPECT_FALSE(FitProbeCalibration(probe, {}, none));
}

TEST(Fit, GateFailsWhenLimitsAreTight) {
  ProbeDescription probe;
  const SpeedData d = Load(6, 100, &probe);
  FitOptions o;
  o.gate = *AcceptanceGate::Parse("alpha_rmse=0.001");
  auto fit = FitProbeCalibration(probe, {d}, o);
  ASSERT_TRUE(fit);
  EXPECT_FALSE(fit->gate.passed);
  ASSERT_EQ(fit->gate.failures.size(), 1U);
}

// Acceptance 1: all 100 fixture files, fit on 490 points, judged on 95 validation points.
TEST(Survey, AeroprobeFleetMeetsIssue2Limits) {
  auto files = FindPcfFiles(kDir);
  ASSERT_TRUE(files) << files.error().ToString();
  ASSERT_EQ(files->size(), 100U);
  auto survey = SurveyFiles(*files, FitOptions{}, SurveyLimits{});
  ASSERT_TRUE(survey) << survey.error().ToString();
  const SurveySummary& s = survey->summary;
  for (const auto& f : s.failures) ADD_FAILURE() << f;
  EXPECT_TRUE(s.passed);
  EXPECT_LE(s.median_alpha_rmse, 0.035);
  EXPECT_LE(s.median_beta_rmse, 0.035);
  EXPECT_GE(s.alpha_within_quantile_limit, 95U);
  EXPECT_GE(s.beta_within_quantile_limit, 95U);
  EXPECT_LE(s.max_alpha_rmse, 0.25);
  EXPECT_LE(s.max_beta_rmse, 0.25);
  EXPECT_LE(s.median_q_rel_rmse, 0.0035);
  EXPECT_LE(s.max_q_rel_rmse, 0.007);
}

// Acceptance 3: M 0.10 + M 0.20 calibrations judged at M 0.15 (interpolated in Mach).
TEST(Survey, MultiSpeedInterpolatesToAnUnseenMach) {
  auto files = FindPcfFiles(kDir);
  ASSERT_TRUE(files);
  SurveyLimits limits;
  limits.median_angle_rmse_deg = 0.06;
  limits.median_q_rel_rmse = 0.007;
  auto survey = SurveyMultiSpeed(*files, {0.10, 0.20}, 0.15, FitOptions{}, limits);
  ASSERT_TRUE(survey) << survey.error().ToString();
  EXPECT_EQ(survey->rows.size(), 20U);
  for (const auto& f : survey->summary.failures) ADD_FAILURE() << f;
  EXPECT_LE(survey->summary.median_alpha_rmse, 0.06);
  EXPECT_LE(survey->summary.median_beta_rmse, 0.06);
}

// Interpolating two speeds beats using the nearest single speed at the unseen Mach.
TEST(Fit, TwoSpeedsBeatOneAtTheMiddleMach) {
  ProbeDescription probe;
  const SpeedData lo = Load(7, 100, &probe);
  const SpeedData hi = Load(7, 200);
  const SpeedData mid = Load(7, 150);
  auto both = FitProbeCalibration(probe, {hi, lo}, FitOptions{});
  auto one = FitProbeCalibration(probe, {lo}, FitOptions{});
  ASSERT_TRUE(both && one);
  ASSERT_EQ(both->calibration.speeds.size(), 2U);
  EXPECT_LT(both->calibration.speeds[0].conditions.mach,
            both->calibration.speeds[1].conditions.mach);
  auto a = ValidateCalibration(both->calibration, mid.validation, 5.0);
  auto b = ValidateCalibration(one->calibration, mid.validation, 5.0);
  ASSERT_TRUE(a && b);
  EXPECT_LT(a->q_rel.rmse, 0.6 * b->q_rel.rmse);
  EXPECT_LT(a->alpha_deg.rmse, 0.1);
  EXPECT_LT(a->beta_deg.rmse, 0.1);
}

}  // namespace
}  // namespace probecal::calibration
