#include "probecal/core/atmosphere.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace probecal::atmosphere {
namespace {

constexpr double kSeaLevelPa = 101325.0;
constexpr double kSeaLevelK = 288.15;

TEST(Atmosphere, SaturationVapourPressure) {
  // Reference values over water: 611 Pa at 0 degC, 2339 Pa at 20 degC.
  EXPECT_NEAR(SaturationVapourPressure(273.15), 611.0, 0.01 * 611.0);
  EXPECT_NEAR(SaturationVapourPressure(293.15), 2339.0, 0.01 * 2339.0);
  EXPECT_NEAR(SaturationVapourPressure(303.15), 4246.0, 0.01 * 4246.0);
  EXPECT_GT(SaturationVapourPressure(300.0), SaturationVapourPressure(290.0));
  const double es = SaturationVapourPressure(295.0);
  EXPECT_DOUBLE_EQ(VapourPressure(295.0, 100.0), es);
  EXPECT_DOUBLE_EQ(VapourPressure(295.0, 40.0), 0.4 * es);
  EXPECT_DOUBLE_EQ(VapourPressure(295.0, 0.0), 0.0);
}

TEST(Atmosphere, DensityDryAndMoist) {
  EXPECT_NEAR(MoistAirDensity(kSeaLevelPa, kSeaLevelK, 0.0), 1.2250, 1e-3);
  EXPECT_DOUBLE_EQ(MoistAirDensity(kSeaLevelPa, kSeaLevelK, 0.0),
                   kSeaLevelPa / (kGasConstantDryAir * kSeaLevelK));
  for (double t : {280.0, 295.0, 310.0}) {
    const double dry = MoistAirDensity(kSeaLevelPa, t, 0.0);
    const double half = MoistAirDensity(kSeaLevelPa, t, 50.0);
    const double wet = MoistAirDensity(kSeaLevelPa, t, 100.0);
    EXPECT_LT(half, dry);
    EXPECT_LT(wet, half);
    // rho = (p - e)/(Rd T) + e/(Rv T) by hand.
    const double e = SaturationVapourPressure(t);
    EXPECT_NEAR(wet,
                (kSeaLevelPa - e) / (kGasConstantDryAir * t) + e / (kGasConstantWaterVapour * t),
                1e-12);
  }
}

TEST(Atmosphere, MachAndDynamicPressureAreInverse) {
  for (double p : {50000.0, kSeaLevelPa}) {
    for (double mach = 0.01; mach < 0.95; mach += 0.037) {
      const double q = DynamicPressureFromMach(mach, p);
      EXPECT_NEAR(MachFromDynamicPressure(q, p), mach, 1e-12);
    }
    // q -> M -> q loses digits to cancellation in (1 + q/p)^(2/7) - 1 when q << p.
    for (double q : {100.0, 5000.0, 20000.0}) {
      EXPECT_NEAR(DynamicPressureFromMach(MachFromDynamicPressure(q, p), p), q, 1e-11 * q);
    }
    EXPECT_NEAR(DynamicPressureFromMach(MachFromDynamicPressure(1.0, p), p), 1.0, 1e-10);
  }
  EXPECT_DOUBLE_EQ(MachFromDynamicPressure(0.0, kSeaLevelPa), 0.0);
  // q_c = p ((1 + 0.2 M^2)^3.5 - 1).
  const double m = 0.3;
  EXPECT_NEAR(DynamicPressureFromMach(m, kSeaLevelPa),
              kSeaLevelPa * (std::pow(1.0 + 0.2 * m * m, 3.5) - 1.0), 1e-9);
}

TEST(Atmosphere, AirspeedTendsToIncompressibleForSmallQ) {
  const double rho = MoistAirDensity(kSeaLevelPa, kSeaLevelK, 0.0);
  const double q = 10.0;
  const double incompressible = std::sqrt(2.0 * q / rho);
  const double u = AirspeedFromDynamicPressure(q, kSeaLevelPa, rho);
  EXPECT_LT(std::abs(u / incompressible - 1.0), 1e-4);
  // Without a static pressure it is exactly the incompressible formula.
  EXPECT_DOUBLE_EQ(AirspeedFromDynamicPressure(q, std::numeric_limits<double>::quiet_NaN(), rho),
                   incompressible);
}

// For the impact pressure q_c of a Mach-M flow, 2 q_c / (rho U^2) = ((1 + 0.2 M^2)^3.5 - 1) /
// (0.7 M^2) = 1 + M^2/4 + M^4/40 + ...: sqrt(2 q_c / rho) overestimates the speed, so the
// compressible airspeed is the smaller of the two (0.78 % at M 0.25).
TEST(Atmosphere, CompressibleAirspeedAtMachQuarter) {
  const double m = 0.25;
  const double rho = MoistAirDensity(kSeaLevelPa, kSeaLevelK, 0.0);
  const double qc = kSeaLevelPa * (std::pow(1.0 + 0.2 * m * m, 3.5) - 1.0);
  const double u = AirspeedFromDynamicPressure(qc, kSeaLevelPa, rho);
  const double a = std::sqrt(kHeatCapacityRatio * kSeaLevelPa / rho);
  EXPECT_NEAR(u, m * a, 1e-9 * u);
  const double incompressible = std::sqrt(2.0 * qc / rho);
  const double factor = (std::pow(1.0 + 0.2 * m * m, 3.5) - 1.0) / (0.7 * m * m);
  EXPECT_NEAR(incompressible / u, std::sqrt(factor), 1e-12);
  EXPECT_NEAR(factor, 1.0 + m * m / 4.0 + std::pow(m, 4) / 40.0, 1e-6);
  EXPECT_GT(incompressible / u - 1.0, 0.0075);
  EXPECT_LT(incompressible / u - 1.0, 0.0080);
}

TEST(Atmosphere, ViscosityAndReynoldsNumber) {
  EXPECT_DOUBLE_EQ(DynamicViscosity(273.15), 1.716e-5);
  EXPECT_NEAR(DynamicViscosity(293.0), 1.81e-5, 0.01 * 1.81e-5);
  // US Standard Atmosphere 1976 form of Sutherland's law: 1.458e-6 T^1.5 / (T + 110.4).
  for (double t = 200.0; t <= 400.0; t += 25.0) {
    const double us76 = 1.458e-6 * std::pow(t, 1.5) / (t + 110.4);
    EXPECT_NEAR(DynamicViscosity(t) / us76, 1.0, 2e-4) << t;
  }
  const double mu = DynamicViscosity(288.15);
  EXPECT_NEAR(ReynoldsNumber(1.225, 30.0, 0.003, 288.15), 1.225 * 30.0 * 0.003 / mu, 1e-9);
  EXPECT_NEAR(ReynoldsNumber(1.225, 30.0, 0.003, 288.15), 6.15e3, 0.01 * 6.15e3);
}

}  // namespace
}  // namespace probecal::atmosphere
