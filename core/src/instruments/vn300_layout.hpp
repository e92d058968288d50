// Internal to the VN-300 codec: the field-size tables of REFERENCE 2.2 and the parse of a
// packet's masks into its layout (which fields, where the payload starts, the total size).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace probecal::instruments::vn_detail {

inline constexpr int kVariableSize = -1;

// Size in bytes of field `field` (combined mask bit 0-30) of group `group` (0-6); 0 for an
// unknown field, kVariableSize for GNSS SatInfo and RawMeas.
int FieldSize(int group, int field);

// The size of a variable-length GNSS field whose bytes start at `bytes` (size: what is left of
// the packet); 0 when `bytes` is too short to hold its count byte.
std::size_t VariableFieldSize(int field, std::span<const std::uint8_t> bytes);

enum class LayoutStatus { kOk, kNeedMore, kBadMask };

struct Layout {
  LayoutStatus status = LayoutStatus::kOk;
  std::array<std::uint32_t, 7> masks{};  // combined type mask per group (bit 15 cleared)
  std::size_t payload_begin = 0;         // offset of the first payload byte
  std::size_t total = 0;                 // packet size including sync and CRC
  std::size_t error_offset = 0;          // where a bad mask was found
  std::string message;                   // why (kBadMask)
};

// `bytes` starts at the sync byte.
Layout ParseLayout(std::span<const std::uint8_t> bytes);

}  // namespace probecal::instruments::vn_detail
