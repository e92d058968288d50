#include "probecal/core/instruments/vn_ascii.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <span>

#include "probecal/core/delimited_text.hpp"
#include "probecal/core/instruments/vn300.hpp"

namespace probecal::instruments {
namespace {

std::unexpected<Error> ErrorAt(std::size_t offset, std::string message) {
  return std::unexpected(
      Error{ErrorCode::kParse, std::move(message), {}, 0, static_cast<std::int64_t>(offset)});
}

std::optional<unsigned> ParseHex(std::string_view s) {
  unsigned value = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value, 16);
  if (s.empty() || ec != std::errc{} || ptr != s.data() + s.size()) return std::nullopt;
  return value;
}

// Offsets of each field in the body for error messages.
struct Field {
  std::string text;
  std::size_t offset;
};

}  // namespace

std::uint8_t VnXorChecksum(std::string_view body) {
  std::uint8_t x = 0;
  for (const char c : body) x = static_cast<std::uint8_t>(x ^ static_cast<std::uint8_t>(c));
  return x;
}

Result<VnAsciiLine> ParseVnAsciiLine(std::string_view line) {
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
  if (line.size() < 3 || line.substr(0, 3) != "$VN") return ErrorAt(0, "not a '$VN' line");
  const std::size_t star = line.rfind('*');
  if (star == std::string_view::npos) return ErrorAt(line.size(), "no '*' before the checksum");
  const std::string_view body = line.substr(1, star - 1);
  const std::string_view sum = line.substr(star + 1);
  VnAsciiLine out;
  if (sum == "XX") {
    out.checksum = VnChecksum::kNotChecked;
  } else if (sum.size() == 2 || sum.size() == 4) {
    const auto sent = ParseHex(sum);
    if (!sent) return ErrorAt(star + 1, "checksum is not hexadecimal: '" + std::string(sum) + "'");
    const unsigned computed =
        sum.size() == 2
            ? VnXorChecksum(body)
            : VnCrc16(std::span(reinterpret_cast<const std::uint8_t*>(body.data()), body.size()));
    if (computed != *sent) {
      char text[96];
      std::snprintf(text, sizeof text, "checksum mismatch: computed %0*X, line has %s",
                    static_cast<int>(sum.size()), computed, std::string(sum).c_str());
      return ErrorAt(star + 1, text);
    }
    out.checksum = sum.size() == 2 ? VnChecksum::kXor8 : VnChecksum::kCrc16;
  } else {
    return ErrorAt(star + 1, "checksum must have 2 or 4 hex digits");
  }
  std::vector<Field> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = body.find(',', start);
    const std::size_t end = comma == std::string_view::npos ? body.size() : comma;
    fields.push_back(Field{std::string(body.substr(start, end - start)), start + 1});
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  out.header = fields.front().text;
  std::size_t first = 1;
  if ((out.header == "VNRRG" || out.header == "VNWRG") && fields.size() > 1) {
    int reg = 0;
    const std::string& t = fields[1].text;
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), reg);
    if (ec != std::errc{} || ptr != t.data() + t.size()) {
      return ErrorAt(fields[1].offset, "register number is not an integer: '" + t + "'");
    }
    out.register_id = reg;
    first = 2;
  }
  for (std::size_t i = first; i < fields.size(); ++i) out.fields.push_back(fields[i].text);

  const bool is_ins = out.header == "VNINS" || (out.header == "VNRRG" && out.register_id == 63);
  const bool is_ymr = out.header == "VNYMR" || (out.header == "VNRRG" && out.register_id == 27);
  if (!is_ins && !is_ymr) return out;
  const std::size_t expected = is_ins ? 15 : 12;
  if (out.fields.size() != expected) {
    return ErrorAt(0, out.header + ": expected " + std::to_string(expected) + " fields, got " +
                          std::to_string(out.fields.size()));
  }
  std::vector<double> v(expected);
  for (std::size_t i = 0; i < expected; ++i) {
    if (is_ins && i == 2) continue;  // status, hexadecimal
    const auto value = text::ParseDouble(out.fields[i]);
    if (!value) {
      return ErrorAt(fields[first + i].offset, "field " + std::to_string(i + 1) +
                                                   " is not a number: '" + out.fields[i] + "'");
    }
    v[i] = *value;
  }
  if (is_ins) {
    const auto status = ParseHex(out.fields[2]);
    if (!status || out.fields[2].size() != 4) {
      return ErrorAt(fields[first + 2].offset, "INS status must be 4 hex digits");
    }
    if (!(v[1] >= 0.0 && v[1] <= 65535.0) || v[1] != std::floor(v[1])) {
      return ErrorAt(fields[first + 1].offset, "GPS week is not an integer");
    }
    VnInsAscii ins;
    ins.gps_tow_s = v[0];
    ins.gps_week = static_cast<int>(v[1]);
    ins.ins_status = static_cast<std::uint16_t>(*status);
    ins.yaw_pitch_roll_deg = {v[3], v[4], v[5]};
    ins.lat_deg = v[6];
    ins.lon_deg = v[7];
    ins.alt_m = v[8];
    ins.velocity_ned_mps = {v[9], v[10], v[11]};
    ins.attitude_uncertainty_deg = v[12];
    ins.position_uncertainty_m = v[13];
    ins.velocity_uncertainty_mps = v[14];
    out.ins = ins;
  } else {
    VnYmrAscii ymr;
    ymr.yaw_pitch_roll_deg = {v[0], v[1], v[2]};
    ymr.mag_gauss = {v[3], v[4], v[5]};
    ymr.accel_mps2 = {v[6], v[7], v[8]};
    ymr.gyro_rad_s = {v[9], v[10], v[11]};
    out.ymr = ymr;
  }
  return out;
}

}  // namespace probecal::instruments
