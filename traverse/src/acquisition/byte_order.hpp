// Fixed-width integers and IEEE floats to and from byte buffers in a stated byte order, for the
// acquisition codecs (DSA3217 packets, serial streamer frames). Internal to the acquisition area.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace probecal::traverse::acquisition_detail {

template <std::endian kOrder, class U>
void PutUnsigned(std::vector<std::uint8_t>& out, U value) {
  constexpr std::size_t n = sizeof(U);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t shift = kOrder == std::endian::little ? 8 * i : 8 * (n - 1 - i);
    out.push_back(static_cast<std::uint8_t>(value >> shift));
  }
}

template <std::endian kOrder, class U>
[[nodiscard]] U GetUnsigned(std::span<const std::uint8_t> bytes, std::size_t at) {
  constexpr std::size_t n = sizeof(U);
  U value = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t shift = kOrder == std::endian::little ? 8 * i : 8 * (n - 1 - i);
    value = static_cast<U>(value | static_cast<U>(static_cast<U>(bytes[at + i]) << shift));
  }
  return value;
}

template <std::endian kOrder>
void PutU16(std::vector<std::uint8_t>& out, std::uint16_t v) {
  PutUnsigned<kOrder>(out, v);
}
template <std::endian kOrder>
void PutU32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  PutUnsigned<kOrder>(out, v);
}
template <std::endian kOrder>
void PutU64(std::vector<std::uint8_t>& out, std::uint64_t v) {
  PutUnsigned<kOrder>(out, v);
}
template <std::endian kOrder>
void PutF32(std::vector<std::uint8_t>& out, float v) {
  PutUnsigned<kOrder>(out, std::bit_cast<std::uint32_t>(v));
}

template <std::endian kOrder>
[[nodiscard]] std::uint16_t GetU16(std::span<const std::uint8_t> b, std::size_t at) {
  return GetUnsigned<kOrder, std::uint16_t>(b, at);
}
template <std::endian kOrder>
[[nodiscard]] std::uint32_t GetU32(std::span<const std::uint8_t> b, std::size_t at) {
  return GetUnsigned<kOrder, std::uint32_t>(b, at);
}
template <std::endian kOrder>
[[nodiscard]] std::uint64_t GetU64(std::span<const std::uint8_t> b, std::size_t at) {
  return GetUnsigned<kOrder, std::uint64_t>(b, at);
}
template <std::endian kOrder>
[[nodiscard]] float GetF32(std::span<const std::uint8_t> b, std::size_t at) {
  return std::bit_cast<float>(GetU32<kOrder>(b, at));
}

}  // namespace probecal::traverse::acquisition_detail
