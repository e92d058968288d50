#include "vn300_layout.hpp"

namespace probecal::instruments::vn_detail {
namespace {

constexpr int V = kVariableSize;
using Table = std::array<std::int8_t, 31>;

// REFERENCE 2.2. Index = bit in the combined type mask; bit 15 is the extension flag.
constexpr std::array<Table, 7> kSizes = {{
    // Common
    {8, 8, 8, 12, 16, 12, 24, 12, 12, 24, 20, 28, 2, 4, 8},
    // Time
    {8, 8, 8, 2, 8, 8, 8, 4, 4, 1},
    // IMU
    {2, 12, 12, 12, 4, 4, 16, 12, 12, 12, 12, 2, 40},
    // GNSS1
    {8, 8, 2, 1, 1, 24, 24, 12, 12, 12, 4, 4, 2, 28, V, 0, V, 2, 8},
    // Attitude
    {2, 12, 16, 36, 12, 12, 12, 12, 12, 12, 28, 24, 12, 4},
    // INS
    {2, 24, 24, 12, 12, 12, 12, 12, 12, 4, 4, 68, 64},
    // GNSS2
    {8, 8, 2, 1, 1, 24, 24, 12, 12, 12, 4, 4, 2, 28, V, 0, V, 2, 8},
}};

constexpr int kSatInfoField = 14;
constexpr int kRawMeasField = 16;

}  // namespace

int FieldSize(int group, int field) {
  if (group < 0 || group >= 7 || field < 0 || field >= 31) return 0;
  return kSizes[static_cast<std::size_t>(group)][static_cast<std::size_t>(field)];
}

std::size_t VariableFieldSize(int field, std::span<const std::uint8_t> bytes) {
  if (field == kSatInfoField) {  // N, reserved, N x 8 bytes
    if (bytes.empty()) return 0;
    return 2 + 8 * static_cast<std::size_t>(bytes[0]);
  }
  if (field == kRawMeasField) {  // tow f64, week u16, N u8, reserved u8, N x 28 bytes
    if (bytes.size() < 11) return 0;
    return 12 + 28 * static_cast<std::size_t>(bytes[10]);
  }
  return 0;
}

Layout ParseLayout(std::span<const std::uint8_t> bytes) {
  Layout layout;
  auto need_more = [&] {
    layout.status = LayoutStatus::kNeedMore;
    return layout;
  };
  auto bad = [&](std::size_t offset, std::string message) {
    layout.status = LayoutStatus::kBadMask;
    layout.error_offset = offset;
    layout.message = std::move(message);
    return layout;
  };
  std::size_t pos = 1;
  if (pos >= bytes.size()) return need_more();
  const std::uint8_t groups = bytes[pos] & 0x7F;
  bool extension = (bytes[pos] & 0x80) != 0;
  ++pos;
  while (extension) {
    if (pos >= bytes.size()) return need_more();
    if ((bytes[pos] & 0x7F) != 0) {
      return bad(pos, "output groups beyond GNSS2 (group byte extension) are not supported");
    }
    extension = (bytes[pos] & 0x80) != 0;
    ++pos;
  }
  if (groups == 0) return bad(1, "packet selects no output group");
  for (int g = 0; g < 7; ++g) {
    if ((groups & (1u << g)) == 0) continue;
    const std::size_t word_offset = pos;
    if (pos + 2 > bytes.size()) return need_more();
    std::uint32_t mask = bytes[pos] | (static_cast<std::uint32_t>(bytes[pos + 1]) << 8);
    pos += 2;
    if (mask & 0x8000u) {
      if (pos + 2 > bytes.size()) return need_more();
      const std::uint32_t ext = bytes[pos] | (static_cast<std::uint32_t>(bytes[pos + 1]) << 8);
      pos += 2;
      if (ext & 0x8000u) return bad(pos - 2, "type word with a second extension");
      mask = (mask & 0x7FFFu) | (ext << 16);
    }
    if (mask == 0) return bad(word_offset, "group " + std::to_string(g + 1) + " selects no field");
    for (int b = 0; b < 31; ++b) {
      if ((mask & (1u << b)) != 0 && FieldSize(g, b) == 0) {
        return bad(word_offset,
                   "unknown field bit " + std::to_string(b) + " in group " + std::to_string(g + 1));
      }
    }
    layout.masks[static_cast<std::size_t>(g)] = mask;
  }
  layout.payload_begin = pos;
  for (int g = 0; g < 7; ++g) {
    const std::uint32_t mask = layout.masks[static_cast<std::size_t>(g)];
    for (int b = 0; b < 31; ++b) {
      if ((mask & (1u << b)) == 0) continue;
      const int size = FieldSize(g, b);
      if (size == kVariableSize) {
        const std::size_t n = VariableFieldSize(b, bytes.subspan(std::min(pos, bytes.size())));
        if (n == 0) return need_more();
        pos += n;
      } else {
        pos += static_cast<std::size_t>(size);
      }
      if (pos > bytes.size()) return need_more();
    }
  }
  layout.total = pos + 2;
  if (layout.total > bytes.size()) return need_more();
  return layout;
}

}  // namespace probecal::instruments::vn_detail
