// Fuzz target: the iMet-XQ reader (all four variants) on arbitrary bytes; what it reads must
// write to a serial log without a crash.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "probecal/core/instruments/imet_xq.hpp"

using namespace probecal::instruments;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto series = ReadImetXq(text);
  if (series) (void)WriteImetXqLog(*series);
  return 0;
}
