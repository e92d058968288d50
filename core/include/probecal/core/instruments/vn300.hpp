// VectorNav VN-300 (also VN-100/200) binary output packets (REFERENCE 2.1-2.3): a packet codec,
// a reader for raw serial captures and the writer the synthetic flight uses. The INS is the
// flight's attitude, rate, position and velocity source, so every packet is CRC-checked and a
// capture that starts mid-packet, or carries ASCII `$VN...` replies between packets, still reads.
//
// Packet: 0xFA | group byte(s) | type words (u16 LE, one per group bit) | payload | CRC-16 BE.
// Field numbers below are bit positions in a group's combined type mask: bits 0-14 in the first
// word, bit 15 the extension flag, bits 16-30 in the extension word (GNSS RawMeas = bit 16).
// Groups (index = group bit): 0 Common, 1 Time, 2 IMU, 3 GNSS1, 4 Attitude, 5 INS, 6 GNSS2.
// Groups behind the group-byte extension (index >= 7) have no size table here: rejected.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "probecal/core/error.hpp"
#include "probecal/core/flight/streams.hpp"

namespace probecal::instruments {

inline constexpr std::uint8_t kVnSync = 0xFA;
inline constexpr int kVnGroupCount = 7;  // groups with a field-size table (REFERENCE 2.2)

enum VnGroup : int {
  kVnCommon = 0,
  kVnTime = 1,
  kVnImu = 2,
  kVnGnss1 = 3,
  kVnAttitude = 4,
  kVnIns = 5,
  kVnGnss2 = 6,
};

// CRC-16/XMODEM (poly 0x1021, init 0, no reflection, no final XOR), as VectorNav uses it.
std::uint16_t VnCrc16(std::span<const std::uint8_t> bytes, std::uint16_t crc = 0);

using Vec3f = std::array<float, 3>;
using Vec3d = std::array<double, 3>;

struct VnTimeUtc {       // Time group field 6
  std::int8_t year = 0;  // years since 2000
  std::uint8_t month = 0, day = 0, hour = 0, minute = 0, second = 0;
  std::uint16_t millisecond = 0;
  bool operator==(const VnTimeUtc&) const = default;
};

struct VnMagPres {  // Common group field 10
  Vec3f mag_gauss{};
  float temperature_c = 0.0f;
  float pressure_kpa = 0.0f;
  bool operator==(const VnMagPres&) const = default;
};

// A field the packet carries that has no typed member below: its bytes as on the wire.
struct VnRawField {
  int group = 0;
  int field = 0;  // bit in the group's combined type mask
  std::vector<std::uint8_t> bytes;
  bool operator==(const VnRawField&) const = default;
};

// One decoded packet. Each member is the field of that group and bit, present when the packet
// carries it; fields without a member are kept in `other` so that Encode(Decode(p)) == p.
struct Vn300Packet {
  struct Common {
    std::optional<std::uint64_t> time_startup_ns;    // 0
    std::optional<std::uint64_t> time_gps_ns;        // 1 (since 1980-01-06)
    std::optional<std::uint64_t> time_sync_in_ns;    // 2
    std::optional<Vec3f> yaw_pitch_roll_deg;         // 3
    std::optional<std::array<float, 4>> quaternion;  // 4 (x, y, z, scalar)
    std::optional<Vec3f> angular_rate_rad_s;         // 5 (body p, q, r)
    std::optional<Vec3d> position_lla;               // 6 (deg, deg, m)
    std::optional<Vec3f> velocity_ned_mps;           // 7
    std::optional<Vec3f> accel_mps2;                 // 8
    std::optional<VnMagPres> mag_pres;               // 10
    std::optional<std::uint16_t> ins_status;         // 12
    std::optional<std::uint32_t> sync_in_count;      // 13
  } common;
  struct Time {
    std::optional<std::uint64_t> time_startup_ns;  // 0
    std::optional<std::uint64_t> time_gps_ns;      // 1
    std::optional<std::uint64_t> gps_tow_ns;       // 2
    std::optional<std::uint16_t> gps_week;         // 3
    std::optional<VnTimeUtc> time_utc;             // 6
    std::optional<std::uint8_t> time_status;       // 9
  } time;
  struct Imu {
    std::optional<float> temperature_c;       // 4
    std::optional<float> pressure_kpa;        // 5
    std::optional<Vec3f> angular_rate_rad_s;  // 10
  } imu;
  struct Gnss {
    std::optional<std::uint64_t> tow_ns;    // 1
    std::optional<std::uint16_t> week;      // 2
    std::optional<std::uint8_t> num_sats;   // 3
    std::optional<std::uint8_t> fix;        // 4 (0 none, 1 time, 2 2D, 3 3D)
    std::optional<Vec3d> position_lla;      // 5
    std::optional<Vec3f> velocity_ned_mps;  // 7
  } gnss1, gnss2;
  struct Attitude {
    std::optional<Vec3f> yaw_pitch_roll_deg;         // 1
    std::optional<std::array<float, 4>> quaternion;  // 2
    std::optional<Vec3f> ypr_uncertainty_deg;        // 8
  } attitude;
  struct Ins {
    std::optional<std::uint16_t> ins_status;        // 0
    std::optional<Vec3d> position_lla;              // 1
    std::optional<Vec3f> velocity_body_mps;         // 3
    std::optional<Vec3f> velocity_ned_mps;          // 4
    std::optional<float> position_uncertainty_m;    // 9
    std::optional<float> velocity_uncertainty_mps;  // 10
  } ins;
  std::vector<VnRawField> other;  // ascending (group, field)
};

// Decodes one whole packet (starting with the sync byte; extra bytes after it are an error).
// Errors name the byte offset in `packet`: bad sync, unknown group or field bits, truncation,
// CRC mismatch.
Result<Vn300Packet> DecodeVn300Packet(std::span<const std::uint8_t> packet);

// The size in bytes of the packet that starts at `bytes[0]` (sync included), computed from its
// masks and the field-size tables; an error if the masks hold unknown bits, kParse with
// offset = bytes.size() when more bytes are needed to know (or to hold) the packet.
Result<std::size_t> Vn300PacketSize(std::span<const std::uint8_t> bytes);

// Encodes with the group and type masks implied by the present fields. A raw field in `other`
// must have the size the tables give (variable GNSS fields: consistent with their count byte).
std::vector<std::uint8_t> EncodeVn300Packet(const Vn300Packet& packet);

struct Vn300StreamResult {
  flight::InsSeries ins;
  std::size_t packets = 0;             // packets with a good CRC
  std::size_t crc_failures = 0;        // sync bytes whose packet failed the CRC
  std::size_t bad_masks = 0;           // sync bytes followed by unknown group/field bits
  std::size_t incomplete_packets = 0;  // good packets missing a field the series needs
  std::size_t ascii_lines = 0;         // `$VN...` lines between packets
  std::size_t skipped_bytes = 0;       // bytes that belong to no packet and no ASCII line
  std::size_t truncated_tail = 0;      // bytes of an incomplete last packet
  std::size_t duplicate_packets = 0;   // packets identical to the one before (dropped)
  std::int64_t first_sync_offset = -1;
};

// Reads a raw serial capture. Each accepted packet gives one InsSeries row: time from
// TimeStartup (Common or Time group), attitude from Common or Attitude YawPitchRoll, rates from
// Common or IMU AngularRate, position and velocity from Common or INS; gps_time_s from TimeGps
// (NaN in rows whose packet lacks it; empty when no packet has it); ins_status from Common or INS
// (empty unless every accepted packet has it). Error (with the offset of the first sync byte,
// or 0) when no packet gives a row.
Result<Vn300StreamResult> ReadVn300Stream(std::string_view bytes);

// One Common-group packet per sample: TimeStartup (+TimeGps when gps_time_s is set and finite),
// YawPitchRoll, AngularRate, Position, Velocity (+InsStatus when set). Times are rounded to the
// nanosecond (negative or non-finite times are written as 0); angles, rates and velocities go
// through f32, the position is f64.
std::string EncodeVn300Binary(const flight::InsSeries& ins);

}  // namespace probecal::instruments
