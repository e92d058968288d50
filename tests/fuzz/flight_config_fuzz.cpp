// libFuzzer target: FLIGHT.json parsing never crashes and every failure is an Error.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "probecal/core/flight/flight_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  auto config = probecal::flight::ParseFlightConfig(bytes, "/fuzz/flight.json");
  if (!config) (void)config.error().ToString();
  return 0;
}
