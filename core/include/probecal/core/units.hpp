// Physical units met in calibration files, DAQ exports and flight logs, and their conversion to SI.
// Column headers carry units as "P1[Torr]" or "T [C]"; ParsePressureUnit/ParseTemperatureUnit
// accept the spellings used by Aeroprobe, Scanivalve and common CSV exports.
#pragma once

#include <numbers>
#include <string_view>

#include "probecal/core/error.hpp"

namespace probecal::units {

inline constexpr double kPascalPerTorr = 101325.0 / 760.0;
inline constexpr double kPascalPerMmHg = 133.322387415;     // conventional millimetre of mercury
inline constexpr double kPascalPerInH2O = 249.08891;        // conventional inch of water (4 degC)
inline constexpr double kPascalPerPsi = 6894.757293168361;  // lbf/in^2
inline constexpr double kPascalPerAtm = 101325.0;
inline constexpr double kZeroCelsiusInKelvin = 273.15;
inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;

constexpr double DegToRad(double deg) { return deg * kRadPerDeg; }
constexpr double RadToDeg(double rad) { return rad * kDegPerRad; }
constexpr double CelsiusToKelvin(double c) { return c + kZeroCelsiusInKelvin; }
constexpr double KelvinToCelsius(double k) { return k - kZeroCelsiusInKelvin; }

enum class PressureUnit {
  kPascal,
  kHectopascal,
  kKilopascal,
  kMillibar,
  kBar,
  kTorr,
  kMmHg,
  kInH2O,
  kPsi,
  kAtm
};
enum class TemperatureUnit { kCelsius, kKelvin };

// Case-insensitive: "Pa", "hPa", "kPa", "mbar", "bar", "Torr", "mmHg", "inH2O", "psi", "atm".
Result<PressureUnit> ParsePressureUnit(std::string_view text);
// "C", "degC", "°C", "K".
Result<TemperatureUnit> ParseTemperatureUnit(std::string_view text);

double PascalPer(PressureUnit unit);
std::string_view Symbol(PressureUnit unit);

inline double ToPascal(double value, PressureUnit unit) { return value * PascalPer(unit); }
inline double ToKelvin(double value, TemperatureUnit unit) {
  return unit == TemperatureUnit::kCelsius ? CelsiusToKelvin(value) : value;
}

}  // namespace probecal::units
