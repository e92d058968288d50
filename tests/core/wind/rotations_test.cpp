// Rotations: L_IB against a composition of axis rotations (Eigen::AngleAxis), orthonormality,
// paper 001 Eq. 7 with its C12 slip corrected, the probe mounting, and body rates from Euler
// rates against the rotation rate of a finite-differenced direction cosine matrix.
#include "probecal/core/wind/rotations.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <vector>

namespace probecal::wind {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Matrix3d Composed(double yaw, double pitch, double roll) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

TEST(BodyToNed, EqualsComposedAxisRotationsAndIsOrthonormal) {
  for (double yaw : {0.0, 37.0, 135.0, -100.0, 359.0}) {
    for (double pitch : {0.0, 12.0, -30.0, 80.0}) {
      for (double roll : {0.0, 25.0, -60.0, 170.0}) {
        const Eigen::Matrix3d l = BodyToNed(yaw * kDeg, pitch * kDeg, roll * kDeg);
        EXPECT_LT((l - Composed(yaw * kDeg, pitch * kDeg, roll * kDeg)).norm(), 1e-14);
        EXPECT_LT((l.transpose() * l - Eigen::Matrix3d::Identity()).norm(), 1e-14);
        EXPECT_NEAR(l.determinant(), 1.0, 1e-14);
      }
    }
  }
}

TEST(BodyToNed, Eq7WithTheC12SlipCorrected) {
  const double psi = 40 * kDeg, theta = 20 * kDeg, phi = -35 * kDeg;
  const Eigen::Matrix3d l_bi = BodyToNed(psi, theta, phi).transpose();
  EXPECT_NEAR(l_bi(0, 0), std::cos(theta) * std::cos(psi), 1e-15);
  EXPECT_NEAR(l_bi(0, 1), std::cos(theta) * std::sin(psi), 1e-15);  // printed: cos(phi) sin(psi)
  EXPECT_GT(std::abs(l_bi(0, 1) - std::cos(phi) * std::sin(psi)), 1e-3);
  EXPECT_NEAR(l_bi(0, 2), -std::sin(theta), 1e-15);
  EXPECT_NEAR(l_bi(1, 2), std::sin(phi) * std::cos(theta), 1e-15);
  EXPECT_NEAR(l_bi(2, 1),
              std::cos(phi) * std::sin(theta) * std::sin(psi) - std::sin(phi) * std::cos(psi),
              1e-15);
}

TEST(BodyToNed, NoseAndWingDirections) {
  // Heading east, nose 10 deg up: the nose points east and up (NED z negative).
  const Eigen::Vector3d nose = BodyToNed(90 * kDeg, 10 * kDeg, 0.0) * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(nose.x(), 0.0, 1e-15);
  EXPECT_NEAR(nose.y(), std::cos(10 * kDeg), 1e-15);
  EXPECT_NEAR(nose.z(), -std::sin(10 * kDeg), 1e-15);
  // Heading north, banked right 30 deg: the starboard wing points east and down.
  const Eigen::Vector3d wing = BodyToNed(0.0, 0.0, 30 * kDeg) * Eigen::Vector3d::UnitY();
  EXPECT_NEAR(wing.y(), std::cos(30 * kDeg), 1e-15);
  EXPECT_NEAR(wing.z(), std::sin(30 * kDeg), 1e-15);
}

TEST(ProbeToBody, MountingAngles) {
  const Eigen::Vector3d axis =
      ProbeToBody({.roll_deg = 0, .pitch_deg = 5, .yaw_deg = 0}) * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(axis.x(), std::cos(5 * kDeg), 1e-15);
  EXPECT_NEAR(axis.z(), -std::sin(5 * kDeg), 1e-15);  // tip above the body x axis
  const Eigen::Vector3d yawed =
      ProbeToBody({.roll_deg = 0, .pitch_deg = 0, .yaw_deg = 3}) * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(yawed.y(), std::sin(3 * kDeg), 1e-15);  // tip to starboard
  EXPECT_TRUE(ProbeToBody({}).isIdentity(0.0));
}

// Attitude trajectory (rad) and its analytic rates.
struct Attitude {
  double yaw, pitch, roll;
};
Attitude At(double t) {
  return {0.3 + 0.4 * t + 0.2 * std::sin(1.1 * t), 0.15 * std::sin(0.7 * t) + 0.05,
          0.5 * std::sin(0.9 * t + 0.2)};
}
Attitude RatesAt(double t) {
  return {0.4 + 0.22 * std::cos(1.1 * t), 0.105 * std::cos(0.7 * t),
          0.45 * std::cos(0.9 * t + 0.2)};
}

// omega_B from dL_IB/dt = L_IB [omega_B x]: the skew part of L^T dL/dt by central differences.
Eigen::Vector3d RatesFromDcm(double t, double h) {
  const auto dcm = [](double s) {
    const Attitude a = At(s);
    return BodyToNed(a.yaw, a.pitch, a.roll);
  };
  const Eigen::Matrix3d w = dcm(t).transpose() * (dcm(t + h) - dcm(t - h)) / (2.0 * h);
  return {0.5 * (w(2, 1) - w(1, 2)), 0.5 * (w(0, 2) - w(2, 0)), 0.5 * (w(1, 0) - w(0, 1))};
}

TEST(BodyRatesFromEuler, MatchesTheRotationRateOfTheDcm) {
  for (double t : {0.0, 1.3, 2.9, 4.4, 7.1}) {
    const Attitude a = At(t), d = RatesAt(t);
    const Eigen::Vector3d pqr = BodyRatesFromEuler(a.pitch, a.roll, d.yaw, d.pitch, d.roll);
    EXPECT_LT((pqr - RatesFromDcm(t, 1e-5)).norm(), 1e-8) << t;
    // Euler rates are not body rates once banked: the difference is large here.
    EXPECT_GT((pqr - Eigen::Vector3d(d.roll, d.pitch, d.yaw)).norm(), 0.01);
  }
}

TEST(BodyRatesFromEuler, SeriesWithWrappedYawMatchesTheDcm) {
  // 100 Hz samples in degrees, yaw wrapped to [0, 360) as an INS logs it (it passes 360).
  std::vector<double> t, yaw, pitch, roll;
  for (int i = 0; i <= 2000; ++i) {
    const double s = 0.01 * i;
    const Attitude a = At(s);
    t.push_back(s);
    yaw.push_back(std::fmod(a.yaw / kDeg + 340.0, 360.0));
    pitch.push_back(a.pitch / kDeg);
    roll.push_back(a.roll / kDeg);
  }
  std::vector<double> p, q, r;
  ASSERT_TRUE(BodyRatesFromEulerSeries(t, yaw, pitch, roll, p, q, r));
  ASSERT_EQ(p.size(), t.size());
  for (std::size_t i = 1; i + 1 < t.size(); i += 37) {
    const Eigen::Vector3d expected = RatesFromDcm(t[i], 1e-5);  // yaw offset does not matter
    EXPECT_NEAR(p[i], expected.x(), 1e-4) << t[i];
    EXPECT_NEAR(q[i], expected.y(), 1e-4) << t[i];
    EXPECT_NEAR(r[i], expected.z(), 1e-4) << t[i];
  }
  EXPECT_FALSE(BodyRatesFromEulerSeries(t, yaw, pitch, std::vector<double>(3), p, q, r));
}

}  // namespace
}  // namespace probecal::wind
