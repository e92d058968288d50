// Acceptance point (issue 2, item 4): a potential-flow hemisphere probe (known analytic pressures)
// is fitted and inverted to < 0.01 deg over +-20 deg.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "hemisphere_probe_model.hpp"
#include "probecal/core/apply_calibration.hpp"
#include "probecal/core/coefficients.hpp"
#include "probecal/core/surface_fit.hpp"

namespace probecal {
namespace {

using testmodel::CalibrationPoints;
using testmodel::HemisphereProbe;

constexpr double kQ = 800.0;   // Pa
constexpr double kPs = -40.0;  // Pa against the transducer reference

// Unoptimised (Debug, sanitizer) builds run the fits some 50 times slower. There the acceptance
// tests skip the selection and use what cross-validation picks in optimised builds (orders
// 7, 7, 8, 8; local k = 18, degree 3 for every output), the local one on fewer random flows,
// against the same bounds.
#ifdef NDEBUG
constexpr bool kOptimisedBuild = true;
#else
constexpr bool kOptimisedBuild = false;
#endif

TEST(HemisphereProbeModel, SignConventionsAndAxialFlow) {
  const HemisphereProbe probe;
  const HolePressures a = probe.PressuresDeg(10.0, 0.0, kQ, kPs);
  EXPECT_GT(a.down, a.up + 1.0);  // alpha > 0: the air arrives from below
  EXPECT_NEAR(a.right, a.left, 1e-9);
  const HolePressures b = probe.PressuresDeg(0.0, 10.0, kQ, kPs);
  EXPECT_GT(b.right, b.left + 1.0);  // beta > 0: the air arrives from starboard
  EXPECT_NEAR(b.down, b.up, 1e-9);
  const HolePressures c = probe.PressuresDeg(-7.0, -12.0, kQ, kPs);
  EXPECT_LT(c.down, c.up);
  EXPECT_LT(c.right, c.left);
  const HolePressures p = probe.PressuresDeg(0.0, 0.0, kQ, kPs);
  EXPECT_NEAR(p.centre, kPs + kQ, 1e-9);  // stagnation point
  // psi = 45 deg: 1 - 9/4 * 1/2 = -1/8.
  for (double side : {p.right, p.left, p.down, p.up}) EXPECT_NEAR(side, kPs - kQ / 8.0, 1e-9);
}

// For the 45 deg hole angle the Treaster-Yocum coefficients have a closed form:
// Cp_yaw = 4 tan(beta) / (1 - r^2 / 2), Cp_pitch = 4 tan(alpha) / (1 - r^2 / 2), r^2 = ta^2 + tb^2.
TEST(HemisphereProbeModel, CoefficientsMatchClosedForm) {
  const HemisphereProbe probe;
  for (double alpha = -20.0; alpha <= 20.0; alpha += 5.0) {
    for (double beta = -20.0; beta <= 20.0; beta += 5.0) {
      const double ta = std::tan(alpha * std::numbers::pi / 180.0);
      const double tb = std::tan(beta * std::numbers::pi / 180.0);
      const double k = 1.0 - 0.5 * (ta * ta + tb * tb);
      const ProbeCoefficients c = ComputeCoefficients(CoefficientDefinition::kTreasterYocum,
                                                      probe.PressuresDeg(alpha, beta, kQ, kPs));
      EXPECT_NEAR(c.cp_yaw, 4.0 * tb / k, 1e-12);
      EXPECT_NEAR(c.cp_pitch, 4.0 * ta / k, 1e-12);
      EXPECT_NEAR(c.denominator, kQ * 1.125 * k / (1.0 + ta * ta + tb * tb), 1e-9);
    }
  }
}

struct InversionErrors {
  double alpha_max = 0.0, beta_max = 0.0, q_rel_max = 0.0, p0_max = 0.0, ps_max = 0.0;
  int flagged = 0;
};

// Applies the calibration to n random flows in +-limit deg (fixed seed) and compares with truth.
InversionErrors Invert(const ProbeCalibration& cal, int n, double limit) {
  const HemisphereProbe probe;
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> angle(-limit, limit);
  std::vector<double> alpha(n), beta(n);
  testmodel::PressureColumns columns;
  for (int i = 0; i < n; ++i) {
    alpha[i] = angle(rng);
    beta[i] = angle(rng);
    columns.Add(probe.PressuresDeg(alpha[i], beta[i], kQ, kPs));
  }
  auto solved = ApplyCalibration(cal, columns.Series());
  EXPECT_TRUE(solved.has_value());
  InversionErrors e;
  if (!solved) return e;
  for (int i = 0; i < n; ++i) {
    e.alpha_max = std::max(e.alpha_max, std::abs(solved->alpha_deg[i] - alpha[i]));
    e.beta_max = std::max(e.beta_max, std::abs(solved->beta_deg[i] - beta[i]));
    e.q_rel_max = std::max(e.q_rel_max, std::abs(solved->dynamic_pressure[i] / kQ - 1.0));
    e.p0_max = std::max(e.p0_max, std::abs(solved->total_pressure[i] - (kPs + kQ)));
    e.ps_max = std::max(e.ps_max, std::abs(solved->static_pressure[i] - kPs));
    e.flagged += solved->flags[i] != 0 ? 1 : 0;
    // NaN never passes a comparison, so count it as a huge error.
    if (!std::isfinite(solved->alpha_deg[i]) || !std::isfinite(solved->beta_deg[i])) {
      e.alpha_max = e.beta_max = 1e9;
    }
  }
  return e;
}

void Print(const char* method, const InversionErrors& e) {
  std::printf(
      "[ hemisphere %s ] max |alpha err| %.3g deg, max |beta err| %.3g deg, "
      "max |q/q_ref - 1| %.3g, max |P0 err| %.3g Pa, max |Ps err| %.3g Pa\n",
      method, e.alpha_max, e.beta_max, e.q_rel_max, e.p0_max, e.ps_max);
}

TEST(HemisphereProbeAcceptance, PolynomialFitInvertsWithinHundredthDegree) {
  const HemisphereProbe probe;
  // 1-degree grid over +-22 deg (a margin against edge effects); judged over +-20 deg.
  const CalibrationPoints pts =
      testmodel::MakeGridPoints(probe, CoefficientDefinition::kTreasterYocum, 22.0, 1.0);
  ASSERT_EQ(pts.cp_yaw.size(), 45u * 45u);
  std::vector<int> orders = {7, 7, 8, 8};
  if (kOptimisedBuild) {
    const InputScaling scaling = InputScaling::FromData(pts.cp_yaw, pts.cp_pitch);
    auto selection = SelectOrdersByCrossValidation(pts.Samples(), scaling, {});
    ASSERT_TRUE(selection.has_value()) << selection.error().message;
    orders = selection->orders;
  }
  std::printf("[ hemisphere poly ] orders: %d %d %d %d\n", orders[0], orders[1], orders[2],
              orders[3]);
  auto speed = testmodel::FitPolynomialSpeed(pts, orders, testmodel::StandardConditions(0.1));
  ASSERT_TRUE(speed.has_value()) << speed.error().message;
  const ProbeCalibration cal =
      testmodel::MakeCalibration({*speed}, CoefficientDefinition::kTreasterYocum);

  const InversionErrors e = Invert(cal, 2000, 20.0);
  Print("poly", e);
  EXPECT_LT(e.alpha_max, 0.01);
  EXPECT_LT(e.beta_max, 0.01);
  EXPECT_LT(e.q_rel_max, 1e-3);
  EXPECT_EQ(e.flagged, 0);
}

TEST(HemisphereProbeAcceptance, LocalFitInvertsWithinHundredthDegree) {
  const HemisphereProbe probe;
  const CalibrationPoints pts =
      testmodel::MakeGridPoints(probe, CoefficientDefinition::kTreasterYocum, 22.0, 1.0);
  // Leave-one-out selection over the default candidates (optimised builds).
  auto speed = kOptimisedBuild
                   ? testmodel::FitLocalSpeed(pts, {}, testmodel::StandardConditions(0.1))
                   : testmodel::LocalSpeed(pts, {18, 3}, testmodel::StandardConditions(0.1));
  ASSERT_TRUE(speed.has_value()) << speed.error().message;
  for (int j = 0; j < kSurfaceOutputCount; ++j) {
    const LocalFitSetting s = speed->local->settings()[j];
    const double loo = speed->local->loo_rmse().empty() ? std::numeric_limits<double>::quiet_NaN()
                                                        : speed->local->loo_rmse()[j];
    std::printf("[ hemisphere local ] %s: k=%d degree=%d loo_rmse=%.3g\n",
                std::string(OutputName(j)).c_str(), s.neighbours, s.degree, loo);
  }
  const ProbeCalibration cal =
      testmodel::MakeCalibration({*speed}, CoefficientDefinition::kTreasterYocum);

  const InversionErrors e = Invert(cal, kOptimisedBuild ? 2000 : 300, 20.0);
  Print("local", e);
  EXPECT_LT(e.alpha_max, 0.01);
  EXPECT_LT(e.beta_max, 0.01);
  EXPECT_LT(e.q_rel_max, 1e-3);
  EXPECT_EQ(e.flagged, 0);
}

}  // namespace
}  // namespace probecal
