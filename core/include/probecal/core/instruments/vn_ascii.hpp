// VectorNav ASCII lines (REFERENCE 2.4): `$VN` + header + `,` + fields + `*` + checksum. The
// checksum is either 2 hex digits (XOR of the bytes between `$` and `*`) or 4 hex digits (the
// CRC-16 of vn300.hpp over the same bytes); `*XX` means "not checked". Typed for the two
// messages the flight side can use: INS solution (VNINS, register 63) and
// yaw/pitch/roll + mag/accel/gyro (VNYMR, register 27), async or as a VNRRG register reply.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "probecal/core/error.hpp"

namespace probecal::instruments {

struct VnInsAscii {
  double gps_tow_s = 0.0;
  int gps_week = 0;
  std::uint16_t ins_status = 0;  // sent as 4 hex digits
  std::array<double, 3> yaw_pitch_roll_deg{};
  double lat_deg = 0.0, lon_deg = 0.0, alt_m = 0.0;
  std::array<double, 3> velocity_ned_mps{};
  double attitude_uncertainty_deg = 0.0, position_uncertainty_m = 0.0;
  double velocity_uncertainty_mps = 0.0;
};

struct VnYmrAscii {
  std::array<double, 3> yaw_pitch_roll_deg{};
  std::array<double, 3> mag_gauss{}, accel_mps2{}, gyro_rad_s{};
};

enum class VnChecksum { kXor8, kCrc16, kNotChecked };

struct VnAsciiLine {
  std::string header;               // "VNINS", "VNYMR", "VNRRG", "VNERR", ...
  int register_id = -1;             // VNRRG / VNWRG: the register number
  std::vector<std::string> fields;  // after the header (and the register number)
  VnChecksum checksum = VnChecksum::kXor8;
  std::optional<VnInsAscii> ins;  // VNINS or VNRRG,63
  std::optional<VnYmrAscii> ymr;  // VNYMR or VNRRG,27
};

// One line, with or without its CR LF. Errors name the byte offset in `line`: no `$VN`, no
// `*`, a bad or wrong checksum, a VNINS/VNYMR with the wrong field count or a non-number.
Result<VnAsciiLine> ParseVnAsciiLine(std::string_view line);

// The 2-digit XOR checksum of the bytes between `$` and `*` (given without them).
std::uint8_t VnXorChecksum(std::string_view body);

}  // namespace probecal::instruments
