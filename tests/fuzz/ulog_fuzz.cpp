// libFuzzer target of the PX4 ULog reader: ReadULog with recovery (then the autopilot series of
// whatever it decoded) and, for inputs of even length, without recovery. Seeds:
// tests/fuzz/corpus/ulog (ulog_seeds.py).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "probecal/core/ulog/ulog_autopilot.hpp"
#include "probecal/core/ulog/ulog_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  if (auto log = probecal::ulog::ReadULog(bytes)) {
    (void)probecal::ulog::ExtractAutopilotFromUlog(*log);
  }
  if ((size & 1) == 0) {  // half of the inputs also without recovery (keeps the runs fast)
    probecal::ulog::ULogReadOptions strict;
    strict.recover = false;
    (void)probecal::ulog::ReadULog(bytes, strict);
  }
  return 0;
}
