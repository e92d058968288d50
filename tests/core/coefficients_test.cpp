#include "probecal/core/coefficients.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hemisphere_probe_model.hpp"
#include "probecal/core/flow_angles.hpp"
#include "probecal/core/units.hpp"

namespace probecal {
namespace {

// Hand-computed reference: Pbar = (40 + 20 + 35 + 5) / 4 = 25, D = 100 - 25 = 75.
constexpr HolePressures kHand{100.0, 40.0, 20.0, 35.0, 5.0};

TEST(Coefficients, TreasterYocumByHand) {
  const ProbeCoefficients c = ComputeCoefficients(CoefficientDefinition::kTreasterYocum, kHand);
  EXPECT_DOUBLE_EQ(c.side_mean, 25.0);
  EXPECT_DOUBLE_EQ(c.denominator, 75.0);
  EXPECT_DOUBLE_EQ(c.cp_yaw, 20.0 / 75.0);    // (right - left) / D
  EXPECT_DOUBLE_EQ(c.cp_pitch, 30.0 / 75.0);  // (down - up) / D
  // P0 = 110, Ps = -5: Cp_total = (100 - 110) / 75, Cp_static = (25 + 5) / 75.
  EXPECT_DOUBLE_EQ(CpTotal(c, kHand.centre, 110.0), -10.0 / 75.0);
  EXPECT_DOUBLE_EQ(CpStatic(c, -5.0), 30.0 / 75.0);
}

// Wide-angle definition as documented in coefficients.hpp: Pbar_w is the mean of the smoothed
// lower hole of each pair, smin(a, b) = (a + b)/2 - (sqrt((a - b)^2 + s^2) - s)/2, with
// s = kWideSmoothing * sqrt(D^2 + (dy^2 + dp^2)/4) and D the Treaster-Yocum denominator.
double SmoothMin(double a, double b, double s) {
  return 0.5 * (a + b) - 0.5 * (std::sqrt((a - b) * (a - b) + s * s) - s);
}

TEST(Coefficients, WideAngleByHand) {
  // D = 75, dy = 20, dp = 30: s = k * sqrt(75^2 + (400 + 900) / 4) = k * sqrt(5950).
  const double s = kWideSmoothing * std::sqrt(5950.0);
  const double side = 0.5 * (SmoothMin(40.0, 20.0, s) + SmoothMin(35.0, 5.0, s));
  const ProbeCoefficients c = ComputeCoefficients(CoefficientDefinition::kWideAngle, kHand);
  EXPECT_NEAR(c.side_mean, side, 1e-12);
  EXPECT_NEAR(c.denominator, 100.0 - side, 1e-12);
  EXPECT_NEAR(c.cp_yaw, 20.0 / (100.0 - side), 1e-14);
  EXPECT_NEAR(c.cp_pitch, 30.0 / (100.0 - side), 1e-14);
  EXPECT_NEAR(CpStatic(c, 0.0), side / (100.0 - side), 1e-14);
  // The smoothed lower-of-pair mean lies between the plain one, (20 + 5) / 2, and Pbar = 25.
  EXPECT_GT(c.side_mean, 12.5);
  EXPECT_LT(c.side_mean, 25.0);
  if (kWideSmoothing == 0.5) {
    EXPECT_NEAR(c.side_mean, 21.2072061, 1e-6);
  }
}

TEST(Coefficients, WideAngleAxisAndSymmetry) {
  // All side holes equal: smin(a, a) = a, so both definitions agree.
  const HolePressures p{100.0, -12.5, -12.5, -12.5, -12.5};
  const ProbeCoefficients ty = ComputeCoefficients(CoefficientDefinition::kTreasterYocum, p);
  const ProbeCoefficients w = ComputeCoefficients(CoefficientDefinition::kWideAngle, p);
  EXPECT_DOUBLE_EQ(w.side_mean, ty.side_mean);
  EXPECT_DOUBLE_EQ(w.denominator, 112.5);
  EXPECT_EQ(w.cp_yaw, 0.0);
  EXPECT_EQ(w.cp_pitch, 0.0);
  // Swapping the high and low hole of each pair flips the signs, not the denominator.
  const HolePressures swapped{100.0, 20.0, 40.0, 5.0, 35.0};
  const ProbeCoefficients a = ComputeCoefficients(CoefficientDefinition::kWideAngle, kHand);
  const ProbeCoefficients b = ComputeCoefficients(CoefficientDefinition::kWideAngle, swapped);
  EXPECT_NEAR(b.side_mean, a.side_mean, 1e-12);
  EXPECT_NEAR(b.cp_yaw, -a.cp_yaw, 1e-14);
  EXPECT_NEAR(b.cp_pitch, -a.cp_pitch, 1e-14);
}

TEST(Coefficients, SignsFollowHoleRoles) {
  const HolePressures p{50.0, 12.0, 10.0, 9.0, 11.0};
  for (auto def : {CoefficientDefinition::kTreasterYocum, CoefficientDefinition::kWideAngle}) {
    const ProbeCoefficients c = ComputeCoefficients(def, p);
    EXPECT_GT(c.cp_yaw, 0.0);    // right > left
    EXPECT_LT(c.cp_pitch, 0.0);  // down < up
  }
}

TEST(Coefficients, ReconstructTotalStaticInvertsDefinitions) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> side(-300.0, 300.0);
  std::uniform_real_distribution<double> extra(50.0, 900.0);
  for (auto def : {CoefficientDefinition::kTreasterYocum, CoefficientDefinition::kWideAngle}) {
    for (int i = 0; i < 200; ++i) {
      HolePressures p{0.0, side(rng), side(rng), side(rng), side(rng)};
      p.centre = std::max({p.right, p.left, p.down, p.up}) + extra(rng);
      const double p0 = p.centre + 0.1 * extra(rng);
      const double ps = side(rng);
      const ProbeCoefficients c = ComputeCoefficients(def, p);
      const TotalStatic ts =
          ReconstructTotalStatic(c, p.centre, CpTotal(c, p.centre, p0), CpStatic(c, ps));
      // Relative to the pressure scale of the sample (absolute where P0 or Ps is near zero).
      const double scale = std::max({1.0, std::abs(p.centre), std::abs(c.side_mean)});
      EXPECT_NEAR(ts.total, p0, 1e-12 * scale);
      EXPECT_NEAR(ts.static_, ps, 1e-12 * scale);
    }
  }
  const ProbeCoefficients c = ComputeCoefficients(CoefficientDefinition::kTreasterYocum, kHand);
  const TotalStatic ts = ReconstructTotalStatic(c, kHand.centre, -0.2, 0.4);
  EXPECT_DOUBLE_EQ(ts.total, 100.0 + 0.2 * 75.0);
  EXPECT_DOUBLE_EQ(ts.static_, 25.0 - 0.4 * 75.0);
}

TEST(Coefficients, ParseAndPrintDefinitions) {
  EXPECT_EQ(ToString(CoefficientDefinition::kTreasterYocum), "treaster-yocum");
  EXPECT_EQ(ToString(CoefficientDefinition::kWideAngle), "wide");
  auto ty = ParseCoefficientDefinition("treaster-yocum");
  ASSERT_TRUE(ty.has_value());
  EXPECT_EQ(*ty, CoefficientDefinition::kTreasterYocum);
  auto wide = ParseCoefficientDefinition("wide");
  ASSERT_TRUE(wide.has_value());
  EXPECT_EQ(*wide, CoefficientDefinition::kWideAngle);
  for (auto def : {CoefficientDefinition::kTreasterYocum, CoefficientDefinition::kWideAngle}) {
    auto back = ParseCoefficientDefinition(ToString(def));
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(*back, def);
  }
  for (const char* junk : {"", "junk", "treaster", "wide angle", " wide"}) {
    auto r = ParseCoefficientDefinition(junk);
    ASSERT_FALSE(r.has_value()) << junk;
    EXPECT_EQ(r.error().code, ErrorCode::kInvalidArgument);
  }
  auto r = ParseCoefficientDefinition("sideways");
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("sideways"), std::string::npos) << r.error().message;
}

// With the 45 deg hemisphere model, the Treaster-Yocum denominator reaches zero at a cone angle of
// 54.7 deg (tan^2 = 2) at every roll; the wide-angle one stays well positive there. (In attached
// potential flow D_w itself reaches zero between 67 and 70 deg cone, so the check stops at 60.)
TEST(Coefficients, WideDenominatorSurvivesLargeConeAngles) {
  const testmodel::HemisphereProbe probe(45.0);
  constexpr double kQ = 500.0;
  for (double cone : {54.0, 57.0, 60.0}) {
    for (double roll = -180.0; roll < 180.0; roll += 15.0) {
      const FlowAngles angles =
          FlowAnglesFromConeRoll(ConeRoll{units::DegToRad(cone), units::DegToRad(roll)});
      const HolePressures p = probe.Pressures(angles, kQ, 0.0);
      const double d_ty = ComputeCoefficients(CoefficientDefinition::kTreasterYocum, p).denominator;
      const double d_wide = ComputeCoefficients(CoefficientDefinition::kWideAngle, p).denominator;
      EXPECT_LT(d_ty, 0.1 * kQ) << "cone " << cone << " roll " << roll;
      EXPECT_GT(d_wide, 0.2 * kQ) << "cone " << cone << " roll " << roll;
    }
  }
  // At small cone angles both are healthy.
  const HolePressures p = probe.PressuresDeg(5.0, -5.0, kQ, 0.0);
  EXPECT_GT(ComputeCoefficients(CoefficientDefinition::kTreasterYocum, p).denominator, kQ);
  EXPECT_GT(ComputeCoefficients(CoefficientDefinition::kWideAngle, p).denominator, kQ);
}

// In a pure sideslip sweep the wide Cp_yaw keeps rising to 62 deg; Treaster-Yocum's changes sign
// at its denominator's zero (54.7 deg).
TEST(Coefficients, WideCpYawStaysMonotonicBeyondTreasterYocum) {
  const testmodel::HemisphereProbe probe(45.0);
  double last_wide = -1.0;
  bool ty_flipped = false;
  for (double beta = 1.0; beta <= 62.0; beta += 1.0) {
    const HolePressures p = probe.PressuresDeg(0.0, beta, 1.0, 0.0);
    const double wide = ComputeCoefficients(CoefficientDefinition::kWideAngle, p).cp_yaw;
    EXPECT_GT(wide, last_wide) << "beta " << beta;
    last_wide = wide;
    ty_flipped |= ComputeCoefficients(CoefficientDefinition::kTreasterYocum, p).cp_yaw < 0.0;
  }
  EXPECT_TRUE(ty_flipped);
}

}  // namespace
}  // namespace probecal
