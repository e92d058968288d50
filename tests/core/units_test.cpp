#include "probecal/core/units.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <string>

namespace probecal::units {
namespace {

TEST(Units, PressureFactors) {
  EXPECT_DOUBLE_EQ(kPascalPerTorr, 101325.0 / 760.0);
  EXPECT_NEAR(kPascalPerTorr, 133.3223684, 1e-6);
  EXPECT_DOUBLE_EQ(PascalPer(PressureUnit::kTorr), 101325.0 / 760.0);
  EXPECT_DOUBLE_EQ(ToPascal(760.0, PressureUnit::kTorr), 101325.0);
  // mmHg is close to, but not the same as, Torr.
  EXPECT_NEAR(PascalPer(PressureUnit::kMmHg) / PascalPer(PressureUnit::kTorr), 1.0, 2e-7);
  EXPECT_NE(PascalPer(PressureUnit::kMmHg), PascalPer(PressureUnit::kTorr));
  EXPECT_DOUBLE_EQ(PascalPer(PressureUnit::kPascal), 1.0);
  EXPECT_DOUBLE_EQ(PascalPer(PressureUnit::kHectopascal), 100.0);
  EXPECT_DOUBLE_EQ(PascalPer(PressureUnit::kKilopascal), 1000.0);
  EXPECT_DOUBLE_EQ(PascalPer(PressureUnit::kMillibar), 100.0);
  EXPECT_DOUBLE_EQ(PascalPer(PressureUnit::kBar), 1e5);
  EXPECT_DOUBLE_EQ(PascalPer(PressureUnit::kAtm), 101325.0);
  EXPECT_NEAR(PascalPer(PressureUnit::kPsi), 6894.757, 1e-3);
  EXPECT_NEAR(PascalPer(PressureUnit::kInH2O), 249.089, 1e-3);
}

TEST(Units, ParsePressureUnitIsCaseInsensitive) {
  const std::pair<const char*, PressureUnit> cases[] = {
      {"Pa", PressureUnit::kPascal},      {"pa", PressureUnit::kPascal},
      {"PA", PressureUnit::kPascal},      {"hPa", PressureUnit::kHectopascal},
      {"kPa", PressureUnit::kKilopascal}, {"KPA", PressureUnit::kKilopascal},
      {"mbar", PressureUnit::kMillibar},  {"mBar", PressureUnit::kMillibar},
      {"bar", PressureUnit::kBar},        {"Torr", PressureUnit::kTorr},
      {"TORR", PressureUnit::kTorr},      {"torr", PressureUnit::kTorr},
      {"mmHg", PressureUnit::kMmHg},      {"inH2O", PressureUnit::kInH2O},
      {"INH2O", PressureUnit::kInH2O},    {"psi", PressureUnit::kPsi},
      {"PSI", PressureUnit::kPsi},        {"atm", PressureUnit::kAtm},
  };
  for (const auto& [text, unit] : cases) {
    auto parsed = ParsePressureUnit(text);
    ASSERT_TRUE(parsed.has_value()) << text;
    EXPECT_EQ(*parsed, unit) << text;
  }
  for (PressureUnit u :
       {PressureUnit::kPascal, PressureUnit::kHectopascal, PressureUnit::kKilopascal,
        PressureUnit::kMillibar, PressureUnit::kBar, PressureUnit::kTorr, PressureUnit::kMmHg,
        PressureUnit::kInH2O, PressureUnit::kPsi, PressureUnit::kAtm}) {
    auto back = ParsePressureUnit(Symbol(u));
    ASSERT_TRUE(back.has_value()) << Symbol(u);
    EXPECT_EQ(*back, u);
  }
}

TEST(Units, UnknownPressureUnitNamesTheUnit) {
  for (const char* junk : {"furlong", "", "P a", "kPa2", "torrs"}) {
    auto parsed = ParsePressureUnit(junk);
    ASSERT_FALSE(parsed.has_value()) << junk;
    EXPECT_EQ(parsed.error().code, ErrorCode::kParse);
    EXPECT_NE(parsed.error().message.find("'" + std::string(junk) + "'"), std::string::npos)
        << parsed.error().message;
  }
}

TEST(Units, TemperatureUnitsAndConversions) {
  for (const char* c : {"C", "c", "degC", "DEGC", "\u00b0C", "celsius", "Celsius"}) {
    auto parsed = ParseTemperatureUnit(c);
    ASSERT_TRUE(parsed.has_value()) << c;
    EXPECT_EQ(*parsed, TemperatureUnit::kCelsius) << c;
  }
  for (const char* k : {"K", "k", "kelvin", "Kelvin"}) {
    auto parsed = ParseTemperatureUnit(k);
    ASSERT_TRUE(parsed.has_value()) << k;
    EXPECT_EQ(*parsed, TemperatureUnit::kKelvin) << k;
  }
  auto bad = ParseTemperatureUnit("F");
  ASSERT_FALSE(bad.has_value());
  EXPECT_NE(bad.error().message.find("'F'"), std::string::npos) << bad.error().message;
  EXPECT_DOUBLE_EQ(CelsiusToKelvin(20.0), 293.15);
  EXPECT_DOUBLE_EQ(KelvinToCelsius(273.15), 0.0);
  EXPECT_DOUBLE_EQ(ToKelvin(15.0, TemperatureUnit::kCelsius), 288.15);
  EXPECT_DOUBLE_EQ(ToKelvin(300.0, TemperatureUnit::kKelvin), 300.0);
  EXPECT_DOUBLE_EQ(ToPascal(1.5, PressureUnit::kKilopascal), 1500.0);
  EXPECT_DOUBLE_EQ(DegToRad(180.0), std::numbers::pi);
  EXPECT_DOUBLE_EQ(RadToDeg(std::numbers::pi / 2), 90.0);
  EXPECT_NEAR(RadToDeg(DegToRad(37.25)), 37.25, 1e-13);
}

}  // namespace
}  // namespace probecal::units
