// Multi-speed calibrations: surfaces are interpolated linearly in the speed variable (Mach here) at
// the sample's own speed, found by a fixed point; speeds outside the calibrated range are flagged.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "hemisphere_probe_model.hpp"
#include "probecal/core/apply_calibration.hpp"
#include "probecal/core/atmosphere.hpp"

namespace probecal {
namespace {

using testmodel::HemisphereProbe;
using testmodel::PressureColumns;

constexpr double kMachLo = 0.1;
constexpr double kMachHi = 0.2;
constexpr double kCpTotalStep = 0.05;  // Cp_total(Mach 0.2) - Cp_total(Mach 0.1), everywhere

// Two speeds with identical surfaces except Cp_total, which differs by a constant.
ProbeCalibration TwoSpeedCalibration() {
  const auto pts = testmodel::MakeGridPoints(HemisphereProbe(),
                                             CoefficientDefinition::kTreasterYocum, 22.0, 2.0);
  const int orders[] = {8, 8, 8, 8};
  auto lo = testmodel::FitPolynomialSpeed(pts, orders, testmodel::StandardConditions(kMachLo));
  auto hi = testmodel::FitPolynomialSpeed(pts, orders, testmodel::StandardConditions(kMachHi));
  EXPECT_TRUE(lo.has_value() && hi.has_value());
  // The first Legendre term is the constant P0(x') P0(y') = 1.
  hi->surfaces[static_cast<int>(SurfaceOutput::kCpTotal)].coefficients[0] += kCpTotalStep;
  // Given in descending order on purpose: MakeCalibration sorts them.
  return testmodel::MakeCalibration({*hi, *lo}, CoefficientDefinition::kTreasterYocum);
}

struct Expected {
  double t;  // interpolation weight of the upper speed
  double total, static_, q;
  double total_lo = 0.0;  // P0 from the lower speed's surfaces alone
  double mach = 0.0;      // the sample's Mach number from its interpolated q
};

// Solves the fixed point by bisection: t = (M(q(t)) - 0.1) / 0.1 with
// q(t) = P0(t) - Ps, P0(t) = Pc - (Cp_total,lo + step t) D, clamped to [0, 1].
Expected Solve(const ProbeCalibration& cal, const HolePressures& p) {
  const SpeedCalibration& lo = cal.speeds[0];
  const double p_abs = cal.speeds[1].conditions.static_pressure_pa;  // no reference column
  const ProbeCoefficients c = ComputeCoefficients(cal.coefficients, p);
  const double cpt = lo.surfaces[2].Evaluate(c.cp_yaw, c.cp_pitch);
  const double cps = lo.surfaces[3].Evaluate(c.cp_yaw, c.cp_pitch);
  const double total_lo = ReconstructTotalStatic(c, p.centre, cpt, cps).total;
  auto at = [&](double t) {
    const TotalStatic ts = ReconstructTotalStatic(c, p.centre, cpt + kCpTotalStep * t, cps);
    const double q = ts.total - ts.static_;
    return Expected{t, ts.total, ts.static_,
                    q, total_lo, atmosphere::MachFromDynamicPressure(q, p_abs)};
  };
  auto excess = [&](double t) {
    const double mach = atmosphere::MachFromDynamicPressure(at(t).q, p_abs);
    return std::clamp((mach - kMachLo) / (kMachHi - kMachLo), 0.0, 1.0) - t;
  };
  double a = 0.0, b = 1.0;
  if (excess(a) <= 0.0) return at(0.0);
  if (excess(b) >= 0.0) return at(1.0);
  for (int i = 0; i < 200 && b - a > 1e-15; ++i) {
    const double m = 0.5 * (a + b);
    (excess(m) > 0.0 ? a : b) = m;
  }
  return at(0.5 * (a + b));
}

TEST(ApplySpeeds, InterpolatesLinearlyInMach) {
  const ProbeCalibration cal = TwoSpeedCalibration();
  ASSERT_TRUE(cal.Validate().has_value());
  ASSERT_DOUBLE_EQ(cal.speeds[0].conditions.mach, kMachLo);
  const HemisphereProbe probe;
  const double ps_abs = 101325.0;
  PressureColumns c;
  const double machs[] = {0.12, 0.15, 0.18};
  for (double m : machs) {
    c.Add(probe.PressuresDeg(6.0, -4.0, atmosphere::DynamicPressureFromMach(m, ps_abs), 0.0));
  }
  ApplySummary summary;
  auto out = ApplyCalibration(cal, c.Series(), {}, &summary);
  ASSERT_TRUE(out.has_value()) << out.error().message;
  for (std::size_t i = 0; i < 3; ++i) {
    const HolePressures p{c.centre[i], c.right[i], c.left[i], c.down[i], c.up[i]};
    const Expected e = Solve(cal, p);
    EXPECT_GT(e.t, 0.05);
    EXPECT_LT(e.t, 0.95);
    EXPECT_NEAR(out->total_pressure[i], e.total, 1e-6) << machs[i];
    EXPECT_NEAR(out->static_pressure[i], e.static_, 1e-6);
    EXPECT_NEAR(out->dynamic_pressure[i], e.q, 1e-6);
    // The sample's Mach from its own q is the one the surfaces were interpolated at.
    const double mach = atmosphere::MachFromDynamicPressure(out->dynamic_pressure[i], ps_abs);
    EXPECT_NEAR((mach - kMachLo) / (kMachHi - kMachLo), e.t, 1e-8);
    // Far from either speed alone: the step shifts P0 by 0.05 t D (tens of Pa here).
    EXPECT_GT(std::abs(e.total - e.total_lo), 5.0);
    EXPECT_EQ(out->flags[i], 0u);
    EXPECT_NEAR(out->alpha_deg[i], 6.0, 0.02);
    EXPECT_NEAR(out->beta_deg[i], -4.0, 0.02);
  }
  EXPECT_EQ(summary.outside_speed, 0u);
}

TEST(ApplySpeeds, OutsideTheRangeIsFlaggedAndClamped) {
  const ProbeCalibration cal = TwoSpeedCalibration();
  const HemisphereProbe probe;
  const double ps_abs = 101325.0;
  PressureColumns c;
  // True Mach 0.05 and 0.3 resolve outside [0.1, 0.2] by more than 2 % of the span; 0.2068
  // resolves (with the upper speed's Cp_total) just above 0.2, within the 2 % tolerance.
  const double machs[] = {0.05, 0.3, 0.2068};
  for (double m : machs) {
    c.Add(probe.PressuresDeg(-3.0, 8.0, atmosphere::DynamicPressureFromMach(m, ps_abs), 0.0));
  }
  ApplySummary summary;
  auto out = ApplyCalibration(cal, c.Series(), {}, &summary);
  ASSERT_TRUE(out.has_value()) << out.error().message;
  const double weights[] = {0.0, 1.0, 1.0};  // the nearest speed is used
  for (std::size_t i = 0; i < 3; ++i) {
    const HolePressures p{c.centre[i], c.right[i], c.left[i], c.down[i], c.up[i]};
    const Expected e = Solve(cal, p);
    EXPECT_DOUBLE_EQ(e.t, weights[i]) << machs[i];
    EXPECT_NEAR(out->total_pressure[i], e.total, 1e-6) << machs[i];
    EXPECT_NEAR(out->dynamic_pressure[i], e.q, 1e-6) << machs[i];
  }
  const double low = Solve(cal, {c.centre[0], c.right[0], c.left[0], c.down[0], c.up[0]}).mach;
  const double edge = Solve(cal, {c.centre[2], c.right[2], c.left[2], c.down[2], c.up[2]}).mach;
  ASSERT_LT(low, 0.098);
  ASSERT_GT(edge, 0.2);
  ASSERT_LT(edge, 0.202);
  EXPECT_NE(out->flags[0] & kFlagOutsideSpeed, 0u);
  EXPECT_NE(out->flags[1] & kFlagOutsideSpeed, 0u);
  EXPECT_EQ(out->flags[2] & kFlagOutsideSpeed, 0u);
  EXPECT_EQ(summary.outside_speed, 2u);
}

}  // namespace
}  // namespace probecal
