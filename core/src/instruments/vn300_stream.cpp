// Reading a raw VN-300 serial capture into an InsSeries, and writing one.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "probecal/core/instruments/vn300.hpp"
#include "vn300_layout.hpp"

namespace probecal::instruments {
namespace {

constexpr double kNsPerSecond = 1e9;
constexpr std::size_t kMaxAsciiLine = 512;

std::span<const std::uint8_t> AsBytes(std::string_view s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

// Length of a `$VN...` line starting at `bytes[0]` (up to and including its LF), or 0 when the
// bytes there are not one: only printable ASCII, TAB and CR before the LF.
std::size_t AsciiLineLength(std::span<const std::uint8_t> bytes) {
  if (bytes.size() < 3 || bytes[0] != '$' || bytes[1] != 'V' || bytes[2] != 'N') return 0;
  const std::size_t limit = std::min(bytes.size(), kMaxAsciiLine);
  for (std::size_t i = 3; i < limit; ++i) {
    const std::uint8_t c = bytes[i];
    if (c == '\n') return i + 1;
    if (c != '\r' && c != '\t' && (c < 0x20 || c > 0x7E)) return 0;
  }
  return 0;
}

template <class T>
const std::optional<T>& FirstOf(const std::optional<T>& a, const std::optional<T>& b) {
  return a ? a : b;
}

struct Row {
  double time_s = 0.0;
  std::optional<double> gps_time_s;
  Vec3f ypr{}, rate{};
  Vec3d lla{};
  Vec3f vel{};
  std::optional<std::uint16_t> status;
};

std::optional<Row> RowOf(const Vn300Packet& p) {
  const auto& time = FirstOf(p.common.time_startup_ns, p.time.time_startup_ns);
  const auto& ypr = FirstOf(p.common.yaw_pitch_roll_deg, p.attitude.yaw_pitch_roll_deg);
  const auto& rate = FirstOf(p.common.angular_rate_rad_s, p.imu.angular_rate_rad_s);
  const auto& lla = FirstOf(p.common.position_lla, p.ins.position_lla);
  const auto& vel = FirstOf(p.common.velocity_ned_mps, p.ins.velocity_ned_mps);
  if (!time || !ypr || !rate || !lla || !vel) return std::nullopt;
  Row row;
  row.time_s = static_cast<double>(*time) / kNsPerSecond;
  if (const auto& gps = FirstOf(p.common.time_gps_ns, p.time.time_gps_ns)) {
    row.gps_time_s = static_cast<double>(*gps) / kNsPerSecond;
  }
  row.ypr = *ypr;
  row.rate = *rate;
  row.lla = *lla;
  row.vel = *vel;
  row.status = FirstOf(p.common.ins_status, p.ins.ins_status);
  return row;
}

void Append(flight::InsSeries& ins, const Row& row, bool& any_gps, bool& all_status) {
  const std::size_t n = ins.time_s.size();
  ins.time_s.push_back(row.time_s);
  if (row.gps_time_s && !any_gps) {
    any_gps = true;
    ins.gps_time_s.assign(n, std::numeric_limits<double>::quiet_NaN());
  }
  if (any_gps) ins.gps_time_s.push_back(row.gps_time_s.value_or(std::nan("")));
  ins.yaw_deg.push_back(row.ypr[0]);
  ins.pitch_deg.push_back(row.ypr[1]);
  ins.roll_deg.push_back(row.ypr[2]);
  ins.p_rad_s.push_back(row.rate[0]);
  ins.q_rad_s.push_back(row.rate[1]);
  ins.r_rad_s.push_back(row.rate[2]);
  ins.lat_deg.push_back(row.lla[0]);
  ins.lon_deg.push_back(row.lla[1]);
  ins.alt_m.push_back(row.lla[2]);
  ins.vn.push_back(row.vel[0]);
  ins.ve.push_back(row.vel[1]);
  ins.vd.push_back(row.vel[2]);
  if (all_status && row.status) {
    ins.ins_status.push_back(*row.status);
  } else {
    all_status = false;
  }
}

std::uint64_t ToNanoseconds(double seconds) {
  if (!std::isfinite(seconds) || seconds <= 0.0) return 0;
  if (seconds >= 1.8e10) return static_cast<std::uint64_t>(1.8e19);  // u64 holds ~584 years
  return static_cast<std::uint64_t>(std::llround(seconds * kNsPerSecond));
}

}  // namespace

// Longer than any VN binary packet (the largest layout is a few hundred bytes).
constexpr std::size_t kMaxTailBytes = 600;

Result<Vn300StreamResult> ReadVn300Stream(std::string_view text) {
  const std::span<const std::uint8_t> bytes = AsBytes(text);
  Vn300StreamResult result;
  bool any_gps = false;
  bool all_status = true;
  std::size_t pos = 0;
  const std::size_t n = bytes.size();
  std::size_t last_sync = 0;               // offset of the last sync byte in the capture
  std::span<const std::uint8_t> previous;  // the last packet appended
  std::size_t packet_end = 0;              // just after the last good packet
  for (std::size_t i = n; i-- > 0;) {
    if (bytes[i] == kVnSync) {
      last_sync = i;
      break;
    }
  }
  while (pos < n) {
    const std::uint8_t c = bytes[pos];
    if (c == '$') {
      const std::size_t len = AsciiLineLength(bytes.subspan(pos));
      if (len > 0) {
        ++result.ascii_lines;
        pos += len;
        continue;
      }
    }
    if (c != kVnSync) {
      ++result.skipped_bytes;
      ++pos;
      continue;
    }
    if (result.first_sync_offset < 0) result.first_sync_offset = static_cast<std::int64_t>(pos);
    const auto rest = bytes.subspan(pos);
    const vn_detail::Layout layout = vn_detail::ParseLayout(rest);
    if (layout.status == vn_detail::LayoutStatus::kBadMask) {
      ++result.bad_masks;
      ++result.skipped_bytes;
      ++pos;
      continue;
    }
    if (layout.status == vn_detail::LayoutStatus::kNeedMore) {
      // Either a packet cut by the end of the capture, or a stray 0xFA: look for another sync.
      if (pos >= last_sync) {
        result.truncated_tail = n - pos;
        break;
      }
      ++result.skipped_bytes;
      ++pos;
      continue;
    }
    const auto packet_bytes = rest.first(layout.total);
    if (VnCrc16(packet_bytes.subspan(1)) != 0) {
      ++result.crc_failures;
      ++result.skipped_bytes;
      ++pos;
      continue;
    }
    auto packet = DecodeVn300Packet(packet_bytes);
    if (!packet) {  // not expected after the layout and CRC checks; resynchronise anyway
      ++result.skipped_bytes;
      ++pos;
      continue;
    }
    ++result.packets;
    const std::size_t at = pos;
    pos += layout.total;
    packet_end = pos;
    if (auto row = RowOf(*packet)) {
      // A packet sent twice (loggers re-send a buffer) is dropped and counted; any other packet
      // that does not advance TimeStartup is an error naming its byte offset (the resampler's
      // "t_in[1001] does not increase" named neither the file nor the place before, issue 17).
      const auto& t = result.ins.time_s;
      if (!t.empty() && !(row->time_s > t.back())) {
        const bool same = previous.size() == packet_bytes.size() &&
                          std::equal(previous.begin(), previous.end(), packet_bytes.begin());
        if (same) {
          ++result.duplicate_packets;
          continue;
        }
        char text_buf[200];
        std::snprintf(text_buf, sizeof text_buf,
                      "VN packet: TimeStartup %.6f s does not follow the previous packet's "
                      "%.6f s",
                      row->time_s, t.back());
        return std::unexpected(
            Error{ErrorCode::kParse, text_buf, {}, 0, static_cast<std::int64_t>(at)});
      }
      previous = packet_bytes;
      Append(result.ins, *row, any_gps, all_status);
    } else {
      ++result.incomplete_packets;
    }
  }
  // A capture cut inside its last packet whose payload holds a 0xFA: the bytes after the last good
  // packet were skipped one by one; they are that packet's start, a truncated tail.
  if (result.truncated_tail == 0 && result.packets > 0 && packet_end < n &&
      bytes[packet_end] == kVnSync && n - packet_end <= kMaxTailBytes &&
      result.skipped_bytes >= n - packet_end) {
    result.truncated_tail = n - packet_end;
    result.skipped_bytes -= n - packet_end;
  }
  if (!all_status) result.ins.ins_status.clear();
  if (result.ins.size() == 0) {
    std::string message =
        result.packets == 0
            ? "no valid VN binary packet"
            : "no VN packet with time, attitude, angular rate, position and velocity";
    message += " (" + std::to_string(result.crc_failures) + " CRC failures, " +
               std::to_string(result.packets) + " good packets, " + std::to_string(n) + " bytes)";
    const std::int64_t offset = result.first_sync_offset >= 0 ? result.first_sync_offset : 0;
    return std::unexpected(Error{ErrorCode::kParse, std::move(message), {}, 0, offset});
  }
  return result;
}

std::string EncodeVn300Binary(const flight::InsSeries& ins) {
  std::string out;
  const std::size_t n = ins.size();
  auto at = [](const std::vector<double>& v, std::size_t i) {
    return i < v.size() ? v[i] : std::numeric_limits<double>::quiet_NaN();
  };
  auto f32 = [](double v) { return static_cast<float>(v); };
  for (std::size_t i = 0; i < n; ++i) {
    Vn300Packet p;
    p.common.time_startup_ns = ToNanoseconds(ins.time_s[i]);
    if (i < ins.gps_time_s.size() && std::isfinite(ins.gps_time_s[i])) {
      p.common.time_gps_ns = ToNanoseconds(ins.gps_time_s[i]);
    }
    p.common.yaw_pitch_roll_deg =
        Vec3f{f32(at(ins.yaw_deg, i)), f32(at(ins.pitch_deg, i)), f32(at(ins.roll_deg, i))};
    p.common.angular_rate_rad_s =
        Vec3f{f32(at(ins.p_rad_s, i)), f32(at(ins.q_rad_s, i)), f32(at(ins.r_rad_s, i))};
    p.common.position_lla = Vec3d{at(ins.lat_deg, i), at(ins.lon_deg, i), at(ins.alt_m, i)};
    p.common.velocity_ned_mps = Vec3f{f32(at(ins.vn, i)), f32(at(ins.ve, i)), f32(at(ins.vd, i))};
    if (i < ins.ins_status.size()) p.common.ins_status = ins.ins_status[i];
    const std::vector<std::uint8_t> bytes = EncodeVn300Packet(p);
    out.append(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  }
  return out;
}

}  // namespace probecal::instruments
