// Issue 7 acceptance 2: paper 001 Eqs. 13-16 against values computed by hand (Python, double
// precision, from the equations as printed), and unit errors rejected with a clear message.
#include "probecal/core/thermodynamics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace probecal::thermodynamics {
namespace {

TEST(Thermodynamics, Eqs13To16AgainstHandComputedValues) {
  // T = 20 C, P = 950 hPa, RH = 50 %.
  EXPECT_NEAR(*PotentialTemperatureK(293.15, 95000.0), 297.4821745183165, 1e-9);
  EXPECT_NEAR(*VapourPressurePa(293.15, 50.0), 1165.6075084296913, 1e-6);
  EXPECT_NEAR(*MixingRatio(95000.0, 1165.6075084296913), 0.00772646202519401, 1e-12);
  EXPECT_NEAR(*VirtualPotentialTemperatureK(293.15, 95000.0, 50.0), 298.88425020031514, 1e-9);
  // T = -10 C, P = 700 hPa, RH = 90 %.
  EXPECT_NEAR(*VirtualPotentialTemperatureK(263.15, 70000.0, 90.0), 291.81817312178384, 1e-9);
  // At the reference pressure theta is T; dry air has no vapour.
  EXPECT_DOUBLE_EQ(*PotentialTemperatureK(288.0, 100000.0), 288.0);
  EXPECT_DOUBLE_EQ(*VirtualPotentialTemperatureK(288.0, 100000.0, 0.0), 288.0);
}

TEST(Thermodynamics, UnitErrorsAreRejectedNamingTheValue) {
  auto celsius = PotentialTemperatureK(20.0, 95000.0);
  ASSERT_FALSE(celsius);
  EXPECT_NE(celsius.error().message.find("degrees Celsius"), std::string::npos);
  auto hpa = PotentialTemperatureK(293.15, 950.0);
  ASSERT_FALSE(hpa);
  EXPECT_NE(hpa.error().message.find("hPa"), std::string::npos);
  auto kpa = PotentialTemperatureK(293.15, 95.0);
  ASSERT_FALSE(kpa);
  EXPECT_NE(kpa.error().message.find("kPa"), std::string::npos);
  auto rh = VapourPressurePa(293.15, 150.0);
  ASSERT_FALSE(rh);
  EXPECT_NE(rh.error().message.find("150"), std::string::npos);
  EXPECT_FALSE(VapourPressurePa(293.15, -1.0));
  EXPECT_FALSE(PotentialTemperatureK(400.0, 95000.0));
  EXPECT_FALSE(MixingRatio(95000.0, 60000.0));
}

TEST(Thermodynamics, SeriesKeepNaNsAndNameTheBadSample) {
  const std::vector<double> t = {293.15, std::nan(""), 293.15, 293.15};
  const std::vector<double> p = {95000.0, 95000.0, 95000.0, 95000.0};
  const std::vector<double> rh = {50.0, 50.0, std::nan(""), 50.0};
  auto s = ComputeThermodynamics(t, p, rh);
  ASSERT_TRUE(s) << s.error().ToString();
  EXPECT_NEAR(s->virtual_potential_temperature_k[0], 298.88425020031514, 1e-9);
  EXPECT_TRUE(std::isnan(s->potential_temperature_k[1]));
  EXPECT_NEAR(s->potential_temperature_k[2], 297.4821745183165, 1e-9);  // no RH: theta only
  EXPECT_TRUE(std::isnan(s->mixing_ratio[2]));
  const std::vector<double> celsius = {293.15, 293.15, 20.0, 293.15};
  auto bad = ComputeThermodynamics(celsius, p, rh);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("sample 2"), std::string::npos) << bad.error().message;
  EXPECT_FALSE(ComputeThermodynamics(t, std::vector<double>{1.0}, rh));
}

}  // namespace
}  // namespace probecal::thermodynamics
