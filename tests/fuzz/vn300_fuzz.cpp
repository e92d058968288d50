// Fuzz target: the VN-300 stream reader, the packet decoder and the VN ASCII line parser on
// arbitrary bytes. A packet that decodes must re-encode to bytes that decode and re-encode to
// themselves.
#include <cstdint>
#include <cstdlib>
#include <span>
#include <string_view>

#include "probecal/core/instruments/vn300.hpp"
#include "probecal/core/instruments/vn_ascii.hpp"

using namespace probecal::instruments;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  (void)ReadVn300Stream(text);
  (void)ParseVnAsciiLine(text);
  const std::span<const std::uint8_t> bytes(data, size);
  if (auto packet = DecodeVn300Packet(bytes)) {
    const auto encoded = EncodeVn300Packet(*packet);
    auto again = DecodeVn300Packet(encoded);
    if (!again || EncodeVn300Packet(*again) != encoded) std::abort();
  }
  return 0;
}
