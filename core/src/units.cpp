#include "probecal/core/units.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <string>
#include <utility>

namespace probecal::units {
namespace {

std::string Lower(std::string_view text) {
  std::string out(text);
  std::ranges::transform(out, out.begin(), [](unsigned char c) { return std::tolower(c); });
  return out;
}

struct PressureSpelling {
  std::string_view name;
  PressureUnit unit;
};

constexpr std::array kPressureSpellings = {
    PressureSpelling{"pa", PressureUnit::kPascal},
    PressureSpelling{"hpa", PressureUnit::kHectopascal},
    PressureSpelling{"kpa", PressureUnit::kKilopascal},
    PressureSpelling{"mbar", PressureUnit::kMillibar},
    PressureSpelling{"bar", PressureUnit::kBar},
    PressureSpelling{"torr", PressureUnit::kTorr},
    PressureSpelling{"mmhg", PressureUnit::kMmHg},
    PressureSpelling{"inh2o", PressureUnit::kInH2O},
    PressureSpelling{"psi", PressureUnit::kPsi},
    PressureSpelling{"atm", PressureUnit::kAtm},
};

}  // namespace

Result<PressureUnit> ParsePressureUnit(std::string_view text) {
  const std::string key = Lower(text);
  for (const auto& s : kPressureSpellings) {
    if (s.name == key) return s.unit;
  }
  return MakeError(ErrorCode::kParse,
                   "unknown pressure unit '" + std::string(text) +
                       "' (expected Pa, hPa, kPa, mbar, bar, Torr, mmHg, inH2O, psi or atm)");
}

Result<TemperatureUnit> ParseTemperatureUnit(std::string_view text) {
  const std::string key = Lower(text);
  if (key == "c" || key == "degc" ||
      key ==
          "\xc2\xb0"
          "c" ||
      key == "celsius") {
    return TemperatureUnit::kCelsius;
  }
  if (key == "k" || key == "kelvin") return TemperatureUnit::kKelvin;
  return MakeError(ErrorCode::kParse,
                   "unknown temperature unit '" + std::string(text) + "' (expected C or K)");
}

double PascalPer(PressureUnit unit) {
  switch (unit) {
    case PressureUnit::kPascal:
      return 1.0;
    case PressureUnit::kHectopascal:
      return 100.0;
    case PressureUnit::kKilopascal:
      return 1000.0;
    case PressureUnit::kMillibar:
      return 100.0;
    case PressureUnit::kBar:
      return 1.0e5;
    case PressureUnit::kTorr:
      return kPascalPerTorr;
    case PressureUnit::kMmHg:
      return kPascalPerMmHg;
    case PressureUnit::kInH2O:
      return kPascalPerInH2O;
    case PressureUnit::kPsi:
      return kPascalPerPsi;
    case PressureUnit::kAtm:
      return kPascalPerAtm;
  }
  return 1.0;
}

std::string_view Symbol(PressureUnit unit) {
  switch (unit) {
    case PressureUnit::kPascal:
      return "Pa";
    case PressureUnit::kHectopascal:
      return "hPa";
    case PressureUnit::kKilopascal:
      return "kPa";
    case PressureUnit::kMillibar:
      return "mbar";
    case PressureUnit::kBar:
      return "bar";
    case PressureUnit::kTorr:
      return "Torr";
    case PressureUnit::kMmHg:
      return "mmHg";
    case PressureUnit::kInH2O:
      return "inH2O";
    case PressureUnit::kPsi:
      return "psi";
    case PressureUnit::kAtm:
      return "atm";
  }
  return "Pa";
}

}  // namespace probecal::units
