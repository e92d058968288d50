#include "probecal/core/flow_angles.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "probecal/core/units.hpp"

namespace probecal {
namespace {

using units::DegToRad;

TEST(FlowAngles, ConeRollRoundTrip) {
  for (double cone = 0.5; cone < 60.0; cone += 3.7) {
    for (double roll = -179.0; roll <= 180.0; roll += 11.3) {
      const ConeRoll cr{DegToRad(cone), DegToRad(roll)};
      const ConeRoll back = ConeRollFromFlowAngles(FlowAnglesFromConeRoll(cr));
      EXPECT_NEAR(back.cone_rad, cr.cone_rad, 1e-12);
      EXPECT_NEAR(std::remainder(back.roll_rad - cr.roll_rad, 2 * std::numbers::pi), 0.0, 1e-12);
    }
  }
}

TEST(FlowAngles, AlphaBetaRoundTripThroughConeRoll) {
  for (double alpha = -60.0; alpha <= 60.0; alpha += 7.5) {
    for (double beta = -60.0; beta <= 60.0; beta += 7.5) {
      const FlowAngles fa{DegToRad(alpha), DegToRad(beta)};
      const ConeRoll cr = ConeRollFromFlowAngles(fa);
      EXPECT_GE(cr.cone_rad, 0.0);
      EXPECT_LT(cr.cone_rad, std::numbers::pi / 2);
      EXPECT_GT(cr.roll_rad, -std::numbers::pi - 1e-15);
      EXPECT_LE(cr.roll_rad, std::numbers::pi + 1e-15);
      const FlowAngles back = FlowAnglesFromConeRoll(cr);
      EXPECT_NEAR(back.alpha_rad, fa.alpha_rad, 1e-12) << alpha << " " << beta;
      EXPECT_NEAR(back.beta_rad, fa.beta_rad, 1e-12) << alpha << " " << beta;
    }
  }
}

TEST(FlowAngles, ZeroConeHasZeroRoll) {
  const ConeRoll cr = ConeRollFromFlowAngles(FlowAngles{0.0, 0.0});
  EXPECT_EQ(cr.cone_rad, 0.0);
  EXPECT_EQ(cr.roll_rad, 0.0);
  // Any roll at zero cone is the axial flow.
  const FlowAngles fa = FlowAnglesFromConeRoll(ConeRoll{0.0, DegToRad(73.0)});
  EXPECT_EQ(fa.alpha_rad, 0.0);
  EXPECT_EQ(fa.beta_rad, 0.0);
}

TEST(FlowAngles, KnownValues) {
  const double ten = DegToRad(10.0);
  const FlowAngles roll0 = FlowAnglesFromConeRoll(ConeRoll{ten, 0.0});
  EXPECT_NEAR(roll0.alpha_rad, 0.0, 1e-15);
  EXPECT_NEAR(roll0.beta_rad, ten, 1e-15);
  const FlowAngles roll90 = FlowAnglesFromConeRoll(ConeRoll{ten, DegToRad(90.0)});
  EXPECT_NEAR(roll90.alpha_rad, ten, 1e-15);
  EXPECT_NEAR(roll90.beta_rad, 0.0, 1e-15);
  const FlowAngles roll180 = FlowAnglesFromConeRoll(ConeRoll{ten, DegToRad(180.0)});
  EXPECT_NEAR(roll180.alpha_rad, 0.0, 1e-15);
  EXPECT_NEAR(roll180.beta_rad, -ten, 1e-15);
  const FlowAngles roll_m90 = FlowAnglesFromConeRoll(ConeRoll{ten, DegToRad(-90.0)});
  EXPECT_NEAR(roll_m90.alpha_rad, -ten, 1e-15);
  EXPECT_NEAR(roll_m90.beta_rad, 0.0, 1e-15);
  // Roll 45: tan(alpha) = tan(beta) = tan(cone) / sqrt(2).
  const FlowAngles roll45 = FlowAnglesFromConeRoll(ConeRoll{DegToRad(30.0), DegToRad(45.0)});
  const double expected = std::atan(std::tan(DegToRad(30.0)) / std::sqrt(2.0));
  EXPECT_NEAR(roll45.alpha_rad, expected, 1e-15);
  EXPECT_NEAR(roll45.beta_rad, expected, 1e-15);
  const ConeRoll pitch = ConeRollFromFlowAngles(FlowAngles{DegToRad(10.0), 0.0});
  EXPECT_NEAR(pitch.cone_rad, DegToRad(10.0), 1e-15);
  EXPECT_NEAR(pitch.roll_rad, DegToRad(90.0), 1e-15);
  const ConeRoll yaw_neg = ConeRollFromFlowAngles(FlowAngles{0.0, DegToRad(-10.0)});
  EXPECT_NEAR(yaw_neg.cone_rad, DegToRad(10.0), 1e-15);
  EXPECT_NEAR(std::abs(yaw_neg.roll_rad), std::numbers::pi, 1e-15);
}

TEST(FlowAngles, BodyDirectionIsNormalisedTangentVector) {
  for (double alpha = -60.0; alpha <= 60.0; alpha += 10.0) {
    for (double beta = -60.0; beta <= 60.0; beta += 10.0) {
      const double ta = std::tan(DegToRad(alpha));
      const double tb = std::tan(DegToRad(beta));
      const double d = std::sqrt(1.0 + ta * ta + tb * tb);
      const Eigen::Vector3d dir = BodyDirection(FlowAngles{DegToRad(alpha), DegToRad(beta)});
      EXPECT_NEAR(dir.norm(), 1.0, 1e-14);
      EXPECT_NEAR(dir.x(), 1.0 / d, 1e-14);
      EXPECT_NEAR(dir.y(), tb / d, 1e-14);
      EXPECT_NEAR(dir.z(), ta / d, 1e-14);
    }
  }
  // alpha > 0: the air presses on the lower (z > 0) side; beta > 0: on starboard (y > 0).
  const Eigen::Vector3d a = BodyDirection(FlowAngles{DegToRad(5.0), 0.0});
  EXPECT_GT(a.z(), 0.0);
  EXPECT_EQ(a.y(), 0.0);
  const Eigen::Vector3d b = BodyDirection(FlowAngles{0.0, DegToRad(5.0)});
  EXPECT_GT(b.y(), 0.0);
  EXPECT_EQ(b.z(), 0.0);
}

TEST(FlowAngles, FlowAnglesFromBodyVelocityInvertsBodyDirection) {
  for (double alpha = -60.0; alpha <= 60.0; alpha += 6.0) {
    for (double beta = -60.0; beta <= 60.0; beta += 6.0) {
      const FlowAngles fa{DegToRad(alpha), DegToRad(beta)};
      for (double speed : {1.0, 0.01, 237.0}) {
        const FlowAngles back = FlowAnglesFromBodyVelocity(speed * BodyDirection(fa));
        EXPECT_NEAR(back.alpha_rad, fa.alpha_rad, 1e-12);
        EXPECT_NEAR(back.beta_rad, fa.beta_rad, 1e-12);
      }
    }
  }
  const FlowAngles fa = FlowAnglesFromBodyVelocity(Eigen::Vector3d(20.0, 20.0, -20.0));
  EXPECT_NEAR(fa.alpha_rad, -std::numbers::pi / 4, 1e-15);
  EXPECT_NEAR(fa.beta_rad, std::numbers::pi / 4, 1e-15);
}

}  // namespace
}  // namespace probecal
