#include "probecal/core/apply_calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "hemisphere_probe_model.hpp"
#include "probecal/core/atmosphere.hpp"
#include "probecal/core/flow_angles.hpp"
#include "probecal/core/units.hpp"

namespace probecal {
namespace {

using testmodel::HemisphereProbe;
using testmodel::PressureColumns;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Single-speed polynomial calibration of the 45 deg hemisphere: 2-deg grid over +-22 deg, orders
// differing per output so the evaluator's zero padding is exercised.
const ProbeCalibration& PolyCalibration() {
  static const ProbeCalibration cal = [] {
    const auto pts = testmodel::MakeGridPoints(HemisphereProbe(),
                                               CoefficientDefinition::kTreasterYocum, 22.0, 2.0);
    const int orders[] = {8, 8, 6, 5};
    auto speed = testmodel::FitPolynomialSpeed(pts, orders, testmodel::StandardConditions(0.1));
    EXPECT_TRUE(speed.has_value());
    return testmodel::MakeCalibration({*speed}, CoefficientDefinition::kTreasterYocum);
  }();
  return cal;
}

struct Direct {
  double alpha, beta, total, static_;
};

// What apply must return: coefficients -> each surface's own Evaluate -> reconstruction.
Direct DirectEvaluation(const ProbeCalibration& cal, const HolePressures& p) {
  const ProbeCoefficients c = ComputeCoefficients(cal.coefficients, p);
  const SpeedCalibration& s = cal.speeds.front();
  double v[kSurfaceOutputCount];
  if (s.UsesLocal()) s.local->Evaluate(c.cp_yaw, c.cp_pitch, v);
  for (int j = 0; j < kSurfaceOutputCount; ++j) {
    if (s.methods[j] == SurfaceMethod::kPolynomial) {
      v[j] = s.surfaces[j].Evaluate(c.cp_yaw, c.cp_pitch);
    }
  }
  const TotalStatic ts = ReconstructTotalStatic(c, p.centre, v[2], v[3]);
  return {v[0], v[1], ts.total, ts.static_};
}

struct Flows {
  std::vector<double> alpha, beta, q, ps;
  PressureColumns columns;
};

// n random flows within +-limit deg, q in [300, 1500] Pa, Ps in [-100, 100] Pa (fixed seed).
Flows RandomFlows(int n, double limit, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> angle(-limit, limit), q(300.0, 1500.0), ps(-100.0, 100.0);
  Flows f;
  const HemisphereProbe probe;
  for (int i = 0; i < n; ++i) {
    f.alpha.push_back(angle(rng));
    f.beta.push_back(angle(rng));
    f.q.push_back(q(rng));
    f.ps.push_back(ps(rng));
    f.columns.Add(probe.PressuresDeg(f.alpha.back(), f.beta.back(), f.q.back(), f.ps.back()));
  }
  return f;
}

HolePressures At(const PressureColumns& c, std::size_t i) {
  return {c.centre[i], c.right[i], c.left[i], c.down[i], c.up[i]};
}

void ExpectMatchesDirect(const ProbeCalibration& cal, const Flows& f, const FlowSolution& out) {
  ASSERT_EQ(out.size(), f.alpha.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const Direct d = DirectEvaluation(cal, At(f.columns, i));
    EXPECT_NEAR(out.alpha_deg[i], d.alpha, 1e-10);
    EXPECT_NEAR(out.beta_deg[i], d.beta, 1e-10);
    EXPECT_NEAR(out.total_pressure[i], d.total, 1e-9);
    EXPECT_NEAR(out.static_pressure[i], d.static_, 1e-9);
    EXPECT_NEAR(out.dynamic_pressure[i], d.total - d.static_, 1e-9);
    // And the model truth, to the fit's accuracy.
    EXPECT_NEAR(out.alpha_deg[i], f.alpha[i], 0.02);
    EXPECT_NEAR(out.beta_deg[i], f.beta[i], 0.02);
    EXPECT_NEAR(out.dynamic_pressure[i] / f.q[i], 1.0, 1e-3);
    EXPECT_NEAR(out.total_pressure[i], f.ps[i] + f.q[i], 1e-3 * f.q[i]);
    EXPECT_NEAR(out.static_pressure[i], f.ps[i], 1e-3 * f.q[i]);
    EXPECT_EQ(out.flags[i], 0u);
  }
}

TEST(ApplyCalibration, ReturnsModelFlowAndMatchesSurfaces) {
  const ProbeCalibration& cal = PolyCalibration();
  const Flows f = RandomFlows(150, 20.0, 1);  // more than two blocks of samples
  ApplySummary summary;
  auto out = ApplyCalibration(cal, f.columns.Series(), {}, &summary);
  ASSERT_TRUE(out.has_value()) << out.error().message;
  ExpectMatchesDirect(cal, f, *out);
  EXPECT_EQ(summary.samples, 150u);
  EXPECT_EQ(summary.invalid + summary.low_denominator + summary.outside_cone, 0u);
}

TEST(ApplyCalibration, SurfacesWithOwnScalingGiveTheSameAnswer) {
  ProbeCalibration cal = PolyCalibration();
  // Refit alpha on a different input scaling: the evaluator can no longer share one basis.
  const auto pts = testmodel::MakeGridPoints(HemisphereProbe(),
                                             CoefficientDefinition::kTreasterYocum, 22.0, 2.0);
  InputScaling other = cal.speeds[0].surfaces[0].scaling;
  other.half_range[0] *= 1.25;
  other.centre[1] += 0.1;
  const int orders[] = {8, 8, 6, 5};
  auto refit = FitPolynomialSurfaces(pts.Samples(), other, orders);
  ASSERT_TRUE(refit.has_value());
  cal.speeds[0].surfaces[0] = (*refit)[0];
  const Flows f = RandomFlows(70, 20.0, 2);
  auto out = ApplyCalibration(cal, f.columns.Series());
  ASSERT_TRUE(out.has_value()) << out.error().message;
  ExpectMatchesDirect(cal, f, *out);
}

TEST(ApplyCalibration, LocalMethodMatchesLocalSurface) {
  const auto pts = testmodel::MakeGridPoints(HemisphereProbe(),
                                             CoefficientDefinition::kTreasterYocum, 22.0, 2.0);
  auto speed = testmodel::LocalSpeed(pts, {18, 3}, testmodel::StandardConditions(0.1));
  ASSERT_TRUE(speed.has_value()) << speed.error().message;
  const ProbeCalibration cal =
      testmodel::MakeCalibration({*speed}, CoefficientDefinition::kTreasterYocum);
  const Flows f = RandomFlows(40, 20.0, 3);
  auto out = ApplyCalibration(cal, f.columns.Series());
  ASSERT_TRUE(out.has_value()) << out.error().message;
  ExpectMatchesDirect(cal, f, *out);
}

TEST(ApplyCalibration, VelocityFollowsBodyDirectionAndAirspeed) {
  const ProbeCalibration& cal = PolyCalibration();
  const FlowConditions& cond = cal.speeds[0].conditions;
  const Flows f = RandomFlows(50, 20.0, 4);
  auto out = ApplyCalibration(cal, f.columns.Series());
  ASSERT_TRUE(out.has_value());
  // No reference pressure: the calibration's static pressure, temperature and humidity apply.
  const double rho = atmosphere::MoistAirDensity(cond.static_pressure_pa, cond.temperature_k,
                                                 cond.relative_humidity_pct);
  for (std::size_t i = 0; i < out->size(); ++i) {
    const double speed = atmosphere::AirspeedFromDynamicPressure(out->dynamic_pressure[i],
                                                                 cond.static_pressure_pa, rho);
    EXPECT_NEAR(out->speed[i], speed, 1e-12 * speed);
    const Eigen::Vector3d dir = BodyDirection(
        FlowAngles{units::DegToRad(out->alpha_deg[i]), units::DegToRad(out->beta_deg[i])});
    const Eigen::Vector3d uvw(out->u[i], out->v[i], out->w[i]);
    EXPECT_LT((uvw - out->speed[i] * dir).norm(), 1e-12 * speed);
    EXPECT_TRUE(std::isnan(out->static_pressure_abs[i]));
  }
}

TEST(ApplyCalibration, AmbientColumnsOverridesAndFallbacks) {
  const ProbeCalibration& cal = PolyCalibration();
  const Flows f = RandomFlows(3, 15.0, 5);
  const std::vector<double> reference = {95000.0, 96000.0, 97000.0};
  const std::vector<double> temperature = {280.0, 290.0, 300.0};
  const std::vector<double> humidity = {0.0, 50.0, 100.0};
  PressureSeries series = f.columns.Series();
  series.reference_pressure = reference;
  series.temperature_k = temperature;
  ApplyOptions options;
  options.ambient.temperature_k = 250.0;  // the column wins over the override
  options.ambient.relative_humidity_pct = 40.0;
  auto out = ApplyCalibration(cal, series, options);
  ASSERT_TRUE(out.has_value());
  for (std::size_t i = 0; i < 3; ++i) {
    const double p_abs = reference[i] + out->static_pressure[i];
    EXPECT_NEAR(out->static_pressure_abs[i], p_abs, 1e-9);
    const double rho = atmosphere::MoistAirDensity(p_abs, temperature[i], 40.0);
    EXPECT_NEAR(out->speed[i],
                atmosphere::AirspeedFromDynamicPressure(out->dynamic_pressure[i], p_abs, rho),
                1e-10);
  }
  series.relative_humidity = humidity;
  series.temperature_k = {};
  auto columns = ApplyCalibration(cal, series, options);
  ASSERT_TRUE(columns.has_value());
  for (std::size_t i = 0; i < 3; ++i) {
    const double p_abs = reference[i] + columns->static_pressure[i];
    const double rho = atmosphere::MoistAirDensity(p_abs, 250.0, humidity[i]);
    EXPECT_NEAR(columns->speed[i],
                atmosphere::AirspeedFromDynamicPressure(columns->dynamic_pressure[i], p_abs, rho),
                1e-10);
  }
}

TEST(ApplyCalibration, InvalidSamplesAreFlaggedAndNaN) {
  const ProbeCalibration& cal = PolyCalibration();
  Flows f = RandomFlows(5, 10.0, 6);
  f.columns.centre[1] = kNaN;
  f.columns.up[2] = std::numeric_limits<double>::infinity();
  // Centre equal to the side mean: denominator 0; below it: negative.
  f.columns.centre[3] =
      0.25 * (f.columns.right[3] + f.columns.left[3] + f.columns.down[3] + f.columns.up[3]);
  f.columns.centre[4] = f.columns.centre[3] - 50.0;
  f.columns.right[4] = f.columns.left[4] = f.columns.down[4] = f.columns.up[4] =
      f.columns.centre[3];
  ApplySummary summary;
  auto out = ApplyCalibration(cal, f.columns.Series(), {}, &summary);
  ASSERT_TRUE(out.has_value());
  EXPECT_EQ(out->flags[0], 0u);
  EXPECT_NEAR(out->alpha_deg[0], f.alpha[0], 0.02);
  for (std::size_t i = 1; i < 5; ++i) {
    EXPECT_EQ(out->flags[i], static_cast<std::uint32_t>(kFlagInvalid)) << i;
    for (const auto* col :
         {&out->alpha_deg, &out->beta_deg, &out->total_pressure, &out->static_pressure,
          &out->dynamic_pressure, &out->speed, &out->u, &out->v, &out->w}) {
      EXPECT_TRUE(std::isnan((*col)[i])) << i;
    }
  }
  EXPECT_EQ(summary.invalid, 4u);
}

// Issue 21 (a local surface extrapolates to finite values where a polynomial does not): a hole
// whose absolute pressure lies at or below vacuum is unresolved, whatever the surfaces give.
TEST(ApplyCalibration, Issue21AHoleBelowVacuumIsUnresolvedWithEitherSurface) {
  const auto pts = testmodel::MakeGridPoints(HemisphereProbe(),
                                             CoefficientDefinition::kTreasterYocum, 22.0, 2.0);
  auto speed = testmodel::LocalSpeed(pts, {18, 2}, testmodel::StandardConditions(0.1));
  ASSERT_TRUE(speed.has_value()) << speed.error().message;
  const ProbeCalibration local =
      testmodel::MakeCalibration({*speed}, CoefficientDefinition::kTreasterYocum);
  for (const ProbeCalibration* cal : {&PolyCalibration(), &local}) {
    Flows f = RandomFlows(3, 5.0, 9);
    const std::vector<double> reference(3, 101325.0);
    f.columns.right[1] -= 200000.0;  // absolute: about -99 kPa
    PressureSeries series = f.columns.Series();
    series.reference_pressure = reference;
    ApplySummary summary;
    auto out = ApplyCalibration(*cal, series, {}, &summary);
    ASSERT_TRUE(out.has_value());
    EXPECT_EQ(out->flags[0], 0u);
    EXPECT_EQ(out->flags[1], static_cast<std::uint32_t>(kFlagInvalid));
    EXPECT_TRUE(std::isnan(out->alpha_deg[1]));
    EXPECT_EQ(summary.invalid, 1u);
  }
}

TEST(ApplyCalibration, ConeAndDenominatorFlags) {
  ProbeCalibration cal = PolyCalibration();
  cal.speeds[0].max_cone_deg = 15.0;
  cal.cone_margin_deg = 1.0;
  // Treaster-Yocum D / q = 1.125 (1 - r^2/2) / (1 + r^2), r = tan(cone): 1.12 at 3 deg, 0.93 at 20.
  cal.min_denominator_fraction = 0.99;
  const HemisphereProbe probe;
  PressureColumns c;
  for (double beta : {3.0, 15.5, 18.0, 20.0}) c.Add(probe.PressuresDeg(0.0, beta, 900.0, 0.0));
  ApplySummary summary;
  auto out = ApplyCalibration(cal, c.Series(), {}, &summary);
  ASSERT_TRUE(out.has_value());
  EXPECT_EQ(out->flags[0], 0u);
  EXPECT_EQ(out->flags[1] & kFlagOutsideCone, 0u);  // within the 1 deg margin
  EXPECT_NE(out->flags[2] & kFlagOutsideCone, 0u);
  EXPECT_NE(out->flags[3] & kFlagOutsideCone, 0u);
  EXPECT_NE(out->flags[3] & kFlagLowDenominator, 0u);
  EXPECT_EQ(out->flags[3] & kFlagInvalid, 0u);
  EXPECT_NEAR(out->beta_deg[3], 20.0, 0.02);  // flagged, still solved
  EXPECT_EQ(summary.outside_cone, 2u);
  EXPECT_GE(summary.low_denominator, 1u);
  EXPECT_EQ(summary.invalid, 0u);
}

// ApplyCalibrationInto gives the same result into reused storage, and an error leaves it empty.
TEST(ApplyCalibration, IntoReusedOutputMatchesAndKeepsCapacity) {
  const ProbeCalibration& cal = PolyCalibration();
  const Flows big = RandomFlows(300, 20.0, 11);
  const Flows small = RandomFlows(70, 15.0, 12);
  FlowSolution out;
  ASSERT_TRUE(ApplyCalibrationInto(cal, big.columns.Series(), {}, out).has_value());
  const double* storage = out.alpha_deg.data();
  ApplySummary summary;
  ASSERT_TRUE(ApplyCalibrationInto(cal, small.columns.Series(), {}, out, &summary).has_value());
  EXPECT_EQ(out.alpha_deg.data(), storage);  // no new allocation for a smaller chunk
  EXPECT_EQ(summary.samples, 70u);
  ExpectMatchesDirect(cal, small, out);
  auto fresh = ApplyCalibration(cal, small.columns.Series());
  ASSERT_TRUE(fresh.has_value());
  EXPECT_EQ(fresh->alpha_deg, out.alpha_deg);
  EXPECT_EQ(fresh->speed, out.speed);
  EXPECT_EQ(fresh->flags, out.flags);
  PressureSeries broken = small.columns.Series();
  broken.up = broken.up.first(5);
  EXPECT_FALSE(ApplyCalibrationInto(cal, broken, {}, out).has_value());
  EXPECT_EQ(out.size(), 0u);
  EXPECT_TRUE(out.alpha_deg.empty());
}

TEST(ApplyCalibration, LengthMismatchAndBadCalibrationAreErrors) {
  const ProbeCalibration& cal = PolyCalibration();
  Flows f = RandomFlows(4, 10.0, 7);
  PressureSeries series = f.columns.Series();
  series.left = series.left.first(3);
  auto out = ApplyCalibration(cal, series);
  ASSERT_FALSE(out.has_value());
  EXPECT_EQ(out.error().code, ErrorCode::kInvalidArgument);
  series = f.columns.Series();
  const std::vector<double> two = {290.0, 291.0};
  series.temperature_k = two;
  EXPECT_FALSE(ApplyCalibration(cal, series).has_value());
  EXPECT_TRUE(ApplyCalibration(cal, PressureSeries{}).has_value());  // nothing to do is fine
  ProbeCalibration empty = cal;
  empty.speeds.clear();
  EXPECT_FALSE(ApplyCalibration(empty, f.columns.Series()).has_value());
}

}  // namespace
}  // namespace probecal
