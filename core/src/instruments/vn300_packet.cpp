// VN-300 packet decode and encode: typed members through one visitor, so that the decode and
// the encode of a field cannot disagree on its group, bit or layout.
#include <algorithm>
#include <array>
#include <bit>
#include <cstdio>
#include <cstring>
#include <tuple>
#include <type_traits>

#include "probecal/core/instruments/vn300.hpp"
#include "vn300_layout.hpp"

namespace probecal::instruments {
namespace {

using vn_detail::FieldSize;
using vn_detail::Layout;
using vn_detail::LayoutStatus;
using vn_detail::ParseLayout;

// Every typed member with its (group, field). P is Vn300Packet or const Vn300Packet.
template <class P, class F>
void VisitTyped(P& p, F&& f) {
  auto& c = p.common;
  f(kVnCommon, 0, c.time_startup_ns);
  f(kVnCommon, 1, c.time_gps_ns);
  f(kVnCommon, 2, c.time_sync_in_ns);
  f(kVnCommon, 3, c.yaw_pitch_roll_deg);
  f(kVnCommon, 4, c.quaternion);
  f(kVnCommon, 5, c.angular_rate_rad_s);
  f(kVnCommon, 6, c.position_lla);
  f(kVnCommon, 7, c.velocity_ned_mps);
  f(kVnCommon, 8, c.accel_mps2);
  f(kVnCommon, 10, c.mag_pres);
  f(kVnCommon, 12, c.ins_status);
  f(kVnCommon, 13, c.sync_in_count);
  auto& t = p.time;
  f(kVnTime, 0, t.time_startup_ns);
  f(kVnTime, 1, t.time_gps_ns);
  f(kVnTime, 2, t.gps_tow_ns);
  f(kVnTime, 3, t.gps_week);
  f(kVnTime, 6, t.time_utc);
  f(kVnTime, 9, t.time_status);
  f(kVnImu, 4, p.imu.temperature_c);
  f(kVnImu, 5, p.imu.pressure_kpa);
  f(kVnImu, 10, p.imu.angular_rate_rad_s);
  for (auto [group, gnss] :
       {std::pair{int{kVnGnss1}, &p.gnss1}, std::pair{int{kVnGnss2}, &p.gnss2}}) {
    f(group, 1, gnss->tow_ns);
    f(group, 2, gnss->week);
    f(group, 3, gnss->num_sats);
    f(group, 4, gnss->fix);
    f(group, 5, gnss->position_lla);
    f(group, 7, gnss->velocity_ned_mps);
  }
  f(kVnAttitude, 1, p.attitude.yaw_pitch_roll_deg);
  f(kVnAttitude, 2, p.attitude.quaternion);
  f(kVnAttitude, 8, p.attitude.ypr_uncertainty_deg);
  f(kVnIns, 0, p.ins.ins_status);
  f(kVnIns, 1, p.ins.position_lla);
  f(kVnIns, 3, p.ins.velocity_body_mps);
  f(kVnIns, 4, p.ins.velocity_ned_mps);
  f(kVnIns, 9, p.ins.position_uncertainty_m);
  f(kVnIns, 10, p.ins.velocity_uncertainty_mps);
}

// Little-endian scalars and the composite types, all of fixed wire size.
template <class T>
void Get(const std::uint8_t* src, T& out) {
  if constexpr (std::is_same_v<T, float>) {
    std::uint32_t u = 0;
    Get(src, u);
    out = std::bit_cast<float>(u);
  } else if constexpr (std::is_same_v<T, double>) {
    std::uint64_t u = 0;
    Get(src, u);
    out = std::bit_cast<double>(u);
  } else if constexpr (std::is_integral_v<T>) {
    std::make_unsigned_t<T> u = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) {
      u = static_cast<std::make_unsigned_t<T>>(
          u | (static_cast<std::make_unsigned_t<T>>(src[i]) << (8 * i)));
    }
    out = static_cast<T>(u);
  } else if constexpr (std::is_same_v<T, VnTimeUtc>) {
    Get(src, out.year);
    Get(src + 1, out.month);
    Get(src + 2, out.day);
    Get(src + 3, out.hour);
    Get(src + 4, out.minute);
    Get(src + 5, out.second);
    Get(src + 6, out.millisecond);
  } else if constexpr (std::is_same_v<T, VnMagPres>) {
    Get(src, out.mag_gauss);
    Get(src + 12, out.temperature_c);
    Get(src + 16, out.pressure_kpa);
  } else {  // std::array
    for (std::size_t i = 0; i < out.size(); ++i) Get(src + i * sizeof(out[0]), out[i]);
  }
}

template <class T>
void Put(std::vector<std::uint8_t>& out, const T& v) {
  if constexpr (std::is_same_v<T, float>) {
    Put(out, std::bit_cast<std::uint32_t>(v));
  } else if constexpr (std::is_same_v<T, double>) {
    Put(out, std::bit_cast<std::uint64_t>(v));
  } else if constexpr (std::is_integral_v<T>) {
    const auto u = static_cast<std::make_unsigned_t<T>>(v);
    for (std::size_t i = 0; i < sizeof(T); ++i)
      out.push_back(static_cast<std::uint8_t>(u >> (8 * i)));
  } else if constexpr (std::is_same_v<T, VnTimeUtc>) {
    Put(out, v.year);
    for (std::uint8_t b : {v.month, v.day, v.hour, v.minute, v.second}) Put(out, b);
    Put(out, v.millisecond);
  } else if constexpr (std::is_same_v<T, VnMagPres>) {
    Put(out, v.mag_gauss);
    Put(out, v.temperature_c);
    Put(out, v.pressure_kpa);
  } else {
    for (const auto& x : v) Put(out, x);
  }
}

template <class T>
constexpr std::size_t WireSize() {
  if constexpr (std::is_same_v<T, VnTimeUtc>) {
    return 8;
  } else if constexpr (std::is_same_v<T, VnMagPres>) {
    return 20;
  } else {
    return sizeof(T);  // scalars and std::array of float/double have no padding
  }
}

std::unexpected<Error> ParseErrorAt(std::size_t offset, std::string message) {
  return std::unexpected(
      Error{ErrorCode::kParse, std::move(message), {}, 0, static_cast<std::int64_t>(offset)});
}

}  // namespace

namespace {

// CRC-16/XMODEM one byte at a time: table[b] is the CRC register after shifting b through it.
constexpr std::array<std::uint16_t, 256> MakeCrcTable() {
  std::array<std::uint16_t, 256> table{};
  for (unsigned b = 0; b < 256; ++b) {
    auto crc = static_cast<std::uint16_t>(b << 8);
    for (int i = 0; i < 8; ++i) {
      crc = static_cast<std::uint16_t>((crc & 0x8000u) ? (crc << 1) ^ 0x1021u : crc << 1);
    }
    table[b] = crc;
  }
  return table;
}
constexpr std::array<std::uint16_t, 256> kCrcTable = MakeCrcTable();

}  // namespace

std::uint16_t VnCrc16(std::span<const std::uint8_t> bytes, std::uint16_t crc) {
  for (const std::uint8_t byte : bytes) {
    crc = static_cast<std::uint16_t>((crc << 8) ^ kCrcTable[(crc >> 8) ^ byte]);
  }
  return crc;
}

Result<std::size_t> Vn300PacketSize(std::span<const std::uint8_t> bytes) {
  if (bytes.empty() || bytes[0] != kVnSync) return ParseErrorAt(0, "no VN sync byte 0xFA");
  const Layout layout = ParseLayout(bytes);
  if (layout.status == LayoutStatus::kNeedMore) {
    return ParseErrorAt(bytes.size(), "truncated VN packet");
  }
  if (layout.status == LayoutStatus::kBadMask) {
    return std::unexpected(Error{ErrorCode::kUnsupported,
                                 layout.message,
                                 {},
                                 0,
                                 static_cast<std::int64_t>(layout.error_offset)});
  }
  return layout.total;
}

Result<Vn300Packet> DecodeVn300Packet(std::span<const std::uint8_t> packet) {
  auto size = Vn300PacketSize(packet);
  if (!size) return std::unexpected(size.error());
  if (*size != packet.size()) {
    return ParseErrorAt(
        *size, std::to_string(packet.size() - *size) + " bytes after the end of the VN packet");
  }
  const std::uint16_t crc = VnCrc16(packet.subspan(1, packet.size() - 3));
  const std::uint16_t sent =
      static_cast<std::uint16_t>((packet[packet.size() - 2] << 8) | packet[packet.size() - 1]);
  if (crc != sent) {
    char text[80];
    std::snprintf(text, sizeof text, "VN packet CRC mismatch (computed 0x%04X, sent 0x%04X)", crc,
                  sent);
    return ParseErrorAt(packet.size() - 2, text);
  }
  const Layout layout = ParseLayout(packet);
  Vn300Packet out;
  std::size_t pos = layout.payload_begin;
  for (int g = 0; g < kVnGroupCount; ++g) {
    const std::uint32_t mask = layout.masks[static_cast<std::size_t>(g)];
    for (int b = 0; b < 31; ++b) {
      if ((mask & (1u << b)) == 0) continue;
      int fixed = FieldSize(g, b);
      const std::size_t n = fixed == vn_detail::kVariableSize
                                ? vn_detail::VariableFieldSize(b, packet.subspan(pos))
                                : static_cast<std::size_t>(fixed);
      bool typed = false;
      VisitTyped(out, [&](int group, int field, auto& member) {
        using T = typename std::remove_reference_t<decltype(member)>::value_type;
        if (group != g || field != b) return;
        if (WireSize<T>() != n) return;  // cannot happen: the tables and the types agree
        T value{};
        Get(packet.data() + pos, value);
        member = value;
        typed = true;
      });
      if (!typed) {
        out.other.push_back(VnRawField{
            g, b,
            std::vector<std::uint8_t>(packet.begin() + static_cast<std::ptrdiff_t>(pos),
                                      packet.begin() + static_cast<std::ptrdiff_t>(pos + n))});
      }
      pos += n;
    }
  }
  return out;
}

std::vector<std::uint8_t> EncodeVn300Packet(const Vn300Packet& packet) {
  struct Item {
    int group;
    int field;
    std::vector<std::uint8_t> bytes;
  };
  std::vector<Item> items;
  VisitTyped(packet, [&](int group, int field, const auto& member) {
    if (!member) return;
    Item item{group, field, {}};
    Put(item.bytes, *member);
    items.push_back(std::move(item));
  });
  for (const VnRawField& raw : packet.other) {
    const int size = FieldSize(raw.group, raw.field);
    if (size == 0) continue;
    const std::size_t expected = size == vn_detail::kVariableSize
                                     ? vn_detail::VariableFieldSize(raw.field, raw.bytes)
                                     : static_cast<std::size_t>(size);
    if (expected == 0 || raw.bytes.size() != expected) continue;
    items.push_back(Item{raw.group, raw.field, raw.bytes});
  }
  // Typed members come first, so a raw duplicate of a typed field is dropped.
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
    return std::tie(a.group, a.field) < std::tie(b.group, b.field);
  });
  items.erase(std::unique(items.begin(), items.end(),
                          [](const Item& a, const Item& b) {
                            return a.group == b.group && a.field == b.field;
                          }),
              items.end());
  std::array<std::uint32_t, kVnGroupCount> masks{};
  for (const Item& item : items) {
    masks[static_cast<std::size_t>(item.group)] |= 1u << item.field;
  }
  std::vector<std::uint8_t> out;
  out.push_back(kVnSync);
  std::uint8_t groups = 0;
  for (int g = 0; g < kVnGroupCount; ++g) {
    if (masks[static_cast<std::size_t>(g)] != 0)
      groups = static_cast<std::uint8_t>(groups | (1u << g));
  }
  out.push_back(groups);
  for (const std::uint32_t mask : masks) {
    if (mask == 0) continue;
    const std::uint32_t high = mask >> 16;
    Put(out, static_cast<std::uint16_t>((mask & 0x7FFFu) | (high != 0 ? 0x8000u : 0u)));
    if (high != 0) Put(out, static_cast<std::uint16_t>(high));
  }
  for (const Item& item : items) out.insert(out.end(), item.bytes.begin(), item.bytes.end());
  const std::uint16_t crc = VnCrc16(std::span(out).subspan(1));
  out.push_back(static_cast<std::uint8_t>(crc >> 8));
  out.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  return out;
}

}  // namespace probecal::instruments
