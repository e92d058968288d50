// Stage angles <-> flow angles, checked against rotations built from axis rotations (Eigen).
#include "probecal/traverse/traverse_kinematics.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "probecal/core/units.hpp"

namespace probecal::traverse {
namespace {

using units::DegToRad;
using units::RadToDeg;

// Independent reference: attitude from axis rotations (z down: +yaw turns the nose right, +pitch
// about y raises it), relative velocity U x_tunnel seen in probe axes.
FlowAngles Reference(StageOrder order, double theta_deg, double psi_deg) {
  const Eigen::Matrix3d rz =
      Eigen::AngleAxisd(DegToRad(psi_deg), Eigen::Vector3d::UnitZ()).matrix();
  const Eigen::Matrix3d ry =
      Eigen::AngleAxisd(DegToRad(theta_deg), Eigen::Vector3d::UnitY()).matrix();
  const Eigen::Matrix3d attitude = order == StageOrder::kYawOuter ? rz * ry : ry * rz;
  return FlowAnglesFromBodyVelocity(attitude.transpose() * Eigen::Vector3d::UnitX());
}

TEST(TraverseKinematics, MatchesRotationsForBothStageOrders) {
  for (StageOrder order : {StageOrder::kYawOuter, StageOrder::kPitchOuter}) {
    TraverseKinematics k;
    k.order = order;
    for (double theta = -30.0; theta <= 30.0; theta += 7.5) {
      for (double psi = -35.0; psi <= 35.0; psi += 7.0) {
        const FlowAngles got = k.FlowFromStage({theta, psi});
        const FlowAngles want = Reference(order, theta, psi);
        EXPECT_NEAR(got.alpha_rad, want.alpha_rad, 1e-12) << theta << " " << psi;
        EXPECT_NEAR(got.beta_rad, want.beta_rad, 1e-12) << theta << " " << psi;
      }
    }
  }
}

TEST(TraverseKinematics, SignsOfTheField) {
  TraverseKinematics k;
  // Nose up: the air arrives from below, alpha > 0; nose right: from the left, beta < 0.
  EXPECT_GT(k.FlowFromStage({10.0, 0.0}).alpha_rad, 0.0);
  EXPECT_NEAR(RadToDeg(k.FlowFromStage({10.0, 0.0}).alpha_rad), 10.0, 1e-12);
  EXPECT_LT(k.FlowFromStage({0.0, 10.0}).beta_rad, 0.0);
  // Yaw outer: alpha is the pitch stage angle whatever the yaw.
  EXPECT_NEAR(RadToDeg(k.FlowFromStage({12.0, 25.0}).alpha_rad), 12.0, 1e-12);
  k.order = StageOrder::kPitchOuter;  // pitch outer: beta is minus the yaw stage angle
  EXPECT_NEAR(RadToDeg(k.FlowFromStage({12.0, 25.0}).beta_rad), -25.0, 1e-12);
}

TEST(TraverseKinematics, InverseWithSignsAndOffsets) {
  for (StageOrder order : {StageOrder::kYawOuter, StageOrder::kPitchOuter}) {
    TraverseKinematics k;
    k.order = order;
    k.pitch_sign = -1.0;
    k.yaw_sign = 1.0;
    k.pitch_zero_deg = 1.25;
    k.yaw_zero_deg = -0.4;
    for (double a = -20.0; a <= 20.0; a += 2.5) {
      for (double b = -20.0; b <= 20.0; b += 2.5) {
        const FlowAngles flow{DegToRad(a), DegToRad(b)};
        const FlowAngles back = k.FlowFromStage(k.StageFromFlow(flow));
        EXPECT_NEAR(back.alpha_rad, flow.alpha_rad, 1e-12);
        EXPECT_NEAR(back.beta_rad, flow.beta_rad, 1e-12);
      }
    }
    // Stage at its zero readings: the probe points into the flow.
    const FlowAngles level = k.FlowFromStage({1.25, -0.4});
    EXPECT_NEAR(level.alpha_rad, 0.0, 1e-15);
    EXPECT_NEAR(level.beta_rad, 0.0, 1e-15);
  }
  TraverseKinematics bad;
  bad.yaw_sign = 2.0;
  EXPECT_FALSE(bad.Validate());
  EXPECT_FALSE(ParseStageOrder("sideways"));
  EXPECT_EQ(*ParseStageOrder("pitch-outer"), StageOrder::kPitchOuter);
}

}  // namespace
}  // namespace probecal::traverse
