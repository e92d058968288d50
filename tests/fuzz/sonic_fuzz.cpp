// Fuzz target: the sonic CSV reader; a file that reads is written again in both time formats.
#include <cstdint>
#include <string_view>

#include "probecal/core/instruments/sonic.hpp"

using namespace probecal::instruments;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (auto file = ReadSonicFile(text)) {
    (void)WriteSonicCsv(file->series, {});
    (void)WriteSonicCsv(file->series, {SonicTimeFormat::kUnixSeconds,
                                       SonicTemperatureUnit::kCelsius, file->height_m, file->site});
  }
  return 0;
}
