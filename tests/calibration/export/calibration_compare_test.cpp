// Comparing calibrations: a calibration against itself (and against its own CSV/.mat import) is
// exactly zero; two probes, two speeds and two methods differ by plausible amounts.
#include "probecal/calibration/calibration_compare.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "export_test_support.hpp"
#include "probecal/calibration/calibration_csv.hpp"
#include "probecal/core/delimited_text.hpp"

namespace probecal::calibration {
namespace {

using export_test::FitDocument;

void Print(const char* what, const CompareReport& r) {
  const ComparePoint& at = r.points[r.alpha_deg.max_index];
  std::printf(
      "%s: %zu points, cone <= %.2f deg, speed %.4f / %.4f\n"
      "  d_alpha rms %.4f max %.4f (at alpha %.2f beta %.2f) bias %.4f\n"
      "  d_beta  rms %.4f max %.4f bias %.4f\n"
      "  q_rel   rms %.5f max %.5f; d_cp_total rms %.5f; d_cp_static rms %.5f\n",
      what, r.points.size(), r.max_cone_deg, r.speed_a, r.speed_b, r.alpha_deg.rmse,
      r.alpha_deg.max_abs, at.alpha_deg, at.beta_deg, r.alpha_deg.bias, r.beta_deg.rmse,
      r.beta_deg.max_abs, r.beta_deg.bias, r.q_rel.rmse, r.q_rel.max_abs, r.cp_total.rmse,
      r.cp_static.rmse);
}

void ExpectExactlyZero(const CompareReport& r) {
  ASSERT_GT(r.points.size(), 200U);
  for (const DifferenceStats* s :
       {&r.alpha_deg, &r.beta_deg, &r.cp_total, &r.cp_static, &r.q_rel}) {
    EXPECT_EQ(s->rmse, 0.0);
    EXPECT_EQ(s->max_abs, 0.0);
    EXPECT_EQ(s->bias, 0.0);
  }
}

TEST(Compare, ACalibrationAgainstItselfIsExactlyZero) {
  for (SurfaceMethod m : {SurfaceMethod::kPolynomial, SurfaceMethod::kLocal}) {
    const CalibrationDocument d =
        FitDocument({"16328-8/16328-8_M100.csv", "16328-8/16328-8_M200.csv"}, m);
    // Local surfaces cost a neighbour search and a small solve per point: a coarser grid.
    CompareOptions options;
    options.grid = m == SurfaceMethod::kLocal ? 25 : 61;
    auto self = CompareCalibrations(d.calibration, d.calibration, options);
    ASSERT_TRUE(self) << self.error().ToString();
    ExpectExactlyZero(*self);
    // The middle of the common range, interpolated like apply.
    EXPECT_DOUBLE_EQ(self->speed_a, 0.5 * (d.calibration.speeds[0].conditions.mach +
                                           d.calibration.speeds[1].conditions.mach));
    auto csv = ParseCalibrationCsv(WriteCalibrationCsv(d), "cal.csv");
    ASSERT_TRUE(csv) << csv.error().ToString();
    auto imported = CompareCalibrations(d.calibration, csv->calibration, options);
    ASSERT_TRUE(imported) << imported.error().ToString();
    ExpectExactlyZero(*imported);
  }
}

TEST(Compare, TwoProbesDifferPlausibly) {
  const CalibrationDocument a =
      FitDocument({"16328-8/16328-8_M100.csv"}, SurfaceMethod::kPolynomial);
  const CalibrationDocument b =
      FitDocument({"16328-9/16328-9_M100.csv"}, SurfaceMethod::kPolynomial);
  auto r = CompareCalibrations(a.calibration, b.calibration);
  ASSERT_TRUE(r) << r.error().ToString();
  Print("16328-8 vs 16328-9 at M0.10", *r);
  // Measured: alpha rms 0.28 max 0.67 bias -0.21 deg, beta rms 0.19 max 0.49 deg, q rms 5.2 %.
  EXPECT_GT(r->points.size(), 2000U);
  EXPECT_GT(r->alpha_deg.max_abs, 0.3);
  EXPECT_LT(r->alpha_deg.max_abs, 1.5);
  EXPECT_GT(r->beta_deg.max_abs, 0.2);
  EXPECT_LT(r->beta_deg.max_abs, 1.2);
  EXPECT_GT(r->q_rel.rmse, 0.02);
  EXPECT_LT(r->q_rel.rmse, 0.10);
  EXPECT_LE(r->alpha_deg.rmse, r->alpha_deg.max_abs);
  for (const ComparePoint& p : r->points) {
    const double ta = std::tan(p.alpha_deg * M_PI / 180), tb = std::tan(p.beta_deg * M_PI / 180);
    ASSERT_LE(std::atan(std::hypot(ta, tb)) * 180 / M_PI, r->max_cone_deg + 1e-9);
  }
  CompareOptions narrow;
  narrow.max_cone_deg = 10.0;
  auto inner = CompareCalibrations(a.calibration, b.calibration, narrow);
  ASSERT_TRUE(inner);
  EXPECT_LT(inner->points.size(), r->points.size() / 2);
  EXPECT_LE(inner->alpha_deg.max_abs, r->alpha_deg.max_abs);
  const ComparePoint& worst = r->points[r->alpha_deg.max_index];
  EXPECT_EQ(std::abs(worst.d_alpha_deg), r->alpha_deg.max_abs);
  // Swapping A and B flips the signs of the angle differences.
  auto swapped = CompareCalibrations(b.calibration, a.calibration);
  ASSERT_TRUE(swapped);
  EXPECT_NEAR(swapped->alpha_deg.bias, -r->alpha_deg.bias, 0.05);
}

TEST(Compare, TwoSpeedsAndTwoMethodsOfOneProbe) {
  const CalibrationDocument m10 =
      FitDocument({"16328-8/16328-8_M100.csv"}, SurfaceMethod::kPolynomial);
  const CalibrationDocument m20 =
      FitDocument({"16328-8/16328-8_M200.csv"}, SurfaceMethod::kPolynomial);
  const CalibrationDocument local =
      FitDocument({"16328-8/16328-8_M100.csv"}, SurfaceMethod::kLocal);
  auto speeds = CompareCalibrations(m10.calibration, m20.calibration);
  ASSERT_TRUE(speeds) << speeds.error().ToString();
  Print("16328-8 M0.10 vs M0.20", *speeds);
  // Measured: alpha rms 0.040 max 0.13 deg, beta rms 0.047 max 0.18 deg, q rms 1.4 %.
  EXPECT_GT(speeds->alpha_deg.max_abs, 0.05);
  EXPECT_LT(speeds->alpha_deg.max_abs, 0.5);
  EXPECT_GT(speeds->q_rel.rmse, 0.005);
  EXPECT_LT(speeds->q_rel.rmse, 0.05);
  // Interpolating M0.10 and M0.20 half way against the M0.15 file's own calibration.
  const CalibrationDocument pair = FitDocument(
      {"16328-8/16328-8_M100.csv", "16328-8/16328-8_M200.csv"}, SurfaceMethod::kPolynomial);
  const CalibrationDocument m15 =
      FitDocument({"16328-8/16328-8_M150.csv"}, SurfaceMethod::kPolynomial);
  CompareOptions at_m15;
  at_m15.speed = m15.calibration.speeds[0].conditions.mach;
  auto between = CompareCalibrations(pair.calibration, m15.calibration, at_m15);
  ASSERT_TRUE(between) << between.error().ToString();
  Print("16328-8 M0.10+M0.20 interpolated vs M0.15", *between);
  EXPECT_DOUBLE_EQ(between->speed_a, *at_m15.speed);
  // Interpolation removes most of the Mach effect on beta and q (alpha keeps a 0.035 deg offset
  // between the M0.15 run and the other two).
  EXPECT_LT(between->beta_deg.rmse, 0.6 * speeds->beta_deg.rmse);
  EXPECT_LT(between->q_rel.rmse, 0.4 * speeds->q_rel.rmse);
  EXPECT_LT(between->alpha_deg.max_abs, speeds->alpha_deg.max_abs);
  CompareOptions coarse;
  coarse.grid = 31;
  auto methods = CompareCalibrations(m10.calibration, local.calibration, coarse);
  ASSERT_TRUE(methods) << methods.error().ToString();
  Print("16328-8 M0.10 poly vs local", *methods);
  // Both fit the same points: they agree to about their validation RMSE (measured 0.022 deg).
  EXPECT_GT(methods->alpha_deg.rmse, 0.0);
  EXPECT_LT(methods->alpha_deg.rmse, 0.05);
  EXPECT_LT(methods->q_rel.rmse, 0.005);
  // Plot table: one row per point.
  const std::string csv = ComparePointsCsv(*methods);
  EXPECT_EQ(text::SplitLines(csv).size(), methods->points.size() + 1);
}

TEST(Compare, RejectsIncomparableInputs) {
  const CalibrationDocument ty =
      FitDocument({"16328-8/16328-8_M100.csv"}, SurfaceMethod::kPolynomial);
  CalibrationDocument wide = ty;
  wide.calibration.coefficients = CoefficientDefinition::kWideAngle;
  auto r = CompareCalibrations(ty.calibration, wide.calibration);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("coefficient definitions"), std::string::npos);
  CompareOptions bad;
  bad.grid = 2;
  EXPECT_FALSE(CompareCalibrations(ty.calibration, ty.calibration, bad));
}

}  // namespace
}  // namespace probecal::calibration
