#include "probecal/traverse/rig_config.hpp"

#include "probecal/core/file_io.hpp"
#include "probecal/core/json_reader.hpp"
#include "probecal/traverse/dsa3217_codec.hpp"
#include "probecal/traverse/streamer_codec.hpp"
#include "probecal/traverse/transport.hpp"

namespace probecal::traverse {
namespace {

using json_support::Reader;
using nlohmann::json;

constexpr std::string_view kSchema = "probecal.rig";
constexpr int kVersion = 1;

Status Serial(const Reader& rd, const json& j, const std::string& path, SerialSettings& s) {
  auto baud = rd.OptionalInteger(j, path, "baud", s.baud);
  auto bits = rd.OptionalInteger(j, path, "data_bits", s.data_bits);
  auto stop = rd.OptionalInteger(j, path, "stop_bits", s.stop_bits);
  auto excl = rd.OptionalBoolean(j, path, "exclusive", s.exclusive);
  if (!baud) return std::unexpected(baud.error());
  if (!bits) return std::unexpected(bits.error());
  if (!stop) return std::unexpected(stop.error());
  if (!excl) return std::unexpected(excl.error());
  s.baud = *baud;
  s.data_bits = *bits;
  s.stop_bits = *stop;
  s.exclusive = *excl;
  const std::string parity = rd.OptionalString(j, "parity");
  if (!parity.empty()) s.parity = parity[0];
  if (auto ok = s.Validate(); !ok) return rd.Fail(path, ok.error().message);
  return {};
}

Result<AxisConfig> Axis(const Reader& rd, const json& j, const std::string& path,
                        const char* name) {
  AxisConfig a;
  a.name = name;
  if (auto ok = rd.OnlyKnown(
          j, path,
          {"motor", "steps_per_degree", "min_deg", "max_deg", "home_deg", "home_direction",
           "speed_deg_s", "accel_deg_s2", "backlash_deg", "approach", "timeout_factor",
           "timeout_margin_s", "poll_interval_s", "home_travel_deg"});
      !ok) {
    return std::unexpected(ok.error());
  }
  auto motor = rd.Integer(j, path, "motor");
  if (!motor) return std::unexpected(motor.error());
  a.motor = *motor;
  for (auto [slot, key] :
       {std::pair{&a.steps_per_degree, "steps_per_degree"}, std::pair{&a.min_deg, "min_deg"},
        std::pair{&a.max_deg, "max_deg"}, std::pair{&a.home_deg, "home_deg"}}) {
    auto v = rd.Number(j, path, key);
    if (!v) return std::unexpected(v.error());
    *slot = *v;
  }
  for (auto [slot, key] :
       {std::pair{&a.speed_deg_s, "speed_deg_s"}, std::pair{&a.accel_deg_s2, "accel_deg_s2"},
        std::pair{&a.backlash_deg, "backlash_deg"}, std::pair{&a.timeout_factor, "timeout_factor"},
        std::pair{&a.timeout_margin_s, "timeout_margin_s"},
        std::pair{&a.poll_interval_s, "poll_interval_s"},
        std::pair{&a.home_travel_deg, "home_travel_deg"}}) {
    if (auto ok = rd.Read(j, path, key, *slot); !ok) return std::unexpected(ok.error());
  }
  const std::string dir = rd.OptionalString(j, "home_direction");
  if (dir == "positive")
    a.home_direction = HomeDirection::kPositive;
  else if (!dir.empty() && dir != "negative") {
    return rd.Fail(path + ".home_direction", "expected negative or positive");
  }
  const std::string approach = rd.OptionalString(j, "approach");
  if (approach == "from-above")
    a.approach = ApproachSide::kFromAbove;
  else if (!approach.empty() && approach != "from-below") {
    return rd.Fail(path + ".approach", "expected from-below or from-above");
  }
  if (auto ok = a.Validate(); !ok) return rd.Fail(path, ok.error().message);
  return a;
}

Result<ChannelConversion> Conversion(const Reader& rd, const json& j, const std::string& path) {
  ChannelConversion c;
  const std::string kind = rd.OptionalString(j, "kind");
  if (kind == "linear")
    c.kind = ChannelConversion::Kind::kLinear;
  else if (kind == "ratiometric")
    c.kind = ChannelConversion::Kind::kRatiometric;
  else if (!kind.empty() && kind != "identity") {
    return rd.Fail(path + ".kind", "expected identity, linear or ratiometric");
  }
  for (auto [slot, key] :
       {std::pair{&c.gain, "gain"}, std::pair{&c.offset, "offset"},
        std::pair{&c.p_min_pa, "p_min_pa"}, std::pair{&c.p_max_pa, "p_max_pa"},
        std::pair{&c.low_fraction, "low_fraction"}, std::pair{&c.high_fraction, "high_fraction"},
        std::pair{&c.nominal_supply, "nominal_supply_v"}}) {
    if (auto ok = rd.Read(j, path, key, *slot); !ok) return std::unexpected(ok.error());
  }
  if (auto ok = c.Validate(); !ok) return rd.Fail(path, ok.error().message);
  return c;
}

Result<ChannelMap> Channels(const Reader& rd, const json& j, const std::string& path,
                            int channel_count) {
  ChannelMap map;
  if (!j.is_object()) return rd.Fail(path, "expected an object of role: channel");
  for (const auto& [key, value] : j.items()) {
    auto role = ParseChannelRole(key);
    if (!role) return rd.Fail(path + "." + key, role.error().message);
    const int r = static_cast<int>(*role);
    const std::string rp = path + "." + key;
    // Checked against the scanner at load, not at the first sample (issue 17).
    auto in_range = [&](std::int64_t ch) -> Status {
      if (ch < 0 || ch >= channel_count) {
        return rd.Fail(rp, "channel " + std::to_string(ch) + " outside 0.." +
                               std::to_string(channel_count - 1) + " of this scanner");
      }
      return {};
    };
    if (value.is_number_integer()) {
      if (auto ok = in_range(value.get<std::int64_t>()); !ok) return std::unexpected(ok.error());
      map.channel[r] = value.get<int>();
      continue;
    }
    auto ch = rd.Integer(value, rp, "channel");
    if (!ch) return std::unexpected(ch.error());
    if (auto ok = in_range(*ch); !ok) return std::unexpected(ok.error());
    map.channel[r] = *ch;
    if (value.contains("conversion")) {
      auto c = Conversion(rd, value["conversion"], rp + ".conversion");
      if (!c) return std::unexpected(c.error());
      map.conversion[r] = *c;
    }
  }
  if (auto ok = map.Validate(); !ok) return rd.Fail(path, ok.error().message);
  return map;
}

Result<TraverseSection> Traverse(const Reader& rd, const json& j) {
  TraverseSection t;
  const std::string controller = rd.OptionalString(j, "controller");
  if (controller == "grbl")
    t.controller = ControllerKind::kGrbl;
  else if (controller != "vxm")
    return rd.Fail("traverse.controller", "expected vxm or grbl");
  auto port = rd.String(j, "traverse", "port");
  if (!port) return std::unexpected(port.error());
  if (auto ok = CheckPortName(*port); !ok) return rd.Fail("traverse.port", ok.error().message);
  t.port = *port;
  if (t.controller == ControllerKind::kGrbl) t.serial.baud = 115200;
  if (auto ok = Serial(rd, j, "traverse", t.serial); !ok) return std::unexpected(ok.error());
  auto timeout = rd.OptionalInteger(j, "traverse", "reply_timeout_ms", t.reply_timeout_ms);
  if (!timeout) return std::unexpected(timeout.error());
  t.reply_timeout_ms = *timeout;
  if (t.reply_timeout_ms < 10 || t.reply_timeout_ms > 60000) {
    return rd.Fail("traverse.reply_timeout_ms", "must lie in 10..60000");
  }
  auto axes = rd.Member(j, "traverse", "axes");
  if (!axes) return std::unexpected(axes.error());
  for (auto [slot, name] : {std::pair{&t.axes.pitch, "pitch"}, std::pair{&t.axes.yaw, "yaw"}}) {
    auto aj = rd.Member(**axes, "traverse.axes", name);
    if (!aj) return std::unexpected(aj.error());
    auto a = Axis(rd, **aj, std::string("traverse.axes.") + name, name);
    if (!a) return std::unexpected(a.error());
    *slot = *a;
  }
  if (j.contains("kinematics")) {
    const json& k = j["kinematics"];
    const std::string order = rd.OptionalString(k, "order");
    if (!order.empty()) {
      auto o = ParseStageOrder(order);
      if (!o) return rd.Fail("traverse.kinematics.order", o.error().message);
      t.axes.kinematics.order = *o;
    }
    TraverseKinematics& km = t.axes.kinematics;
    for (auto [slot, key] :
         {std::pair{&km.pitch_sign, "pitch_sign"}, std::pair{&km.yaw_sign, "yaw_sign"},
          std::pair{&km.pitch_zero_deg, "pitch_zero_deg"},
          std::pair{&km.yaw_zero_deg, "yaw_zero_deg"}}) {
      if (auto ok = rd.Read(k, "traverse.kinematics", key, *slot); !ok) {
        return std::unexpected(ok.error());
      }
    }
  }
  if (auto ok = t.axes.Validate(); !ok) return rd.Fail("traverse", ok.error().message);
  return t;
}

Result<ScannerSection> Scanner(const Reader& rd, const json& j) {
  ScannerSection s;
  const std::string driver = rd.OptionalString(j, "driver");
  if (driver == "streamer")
    s.driver = ScannerKind::kSerialStreamer;
  else if (driver != "dsa3217")
    return rd.Fail("scanner.driver", "expected dsa3217 or streamer");
  auto port = rd.String(j, "scanner", "port");
  if (!port) return std::unexpected(port.error());
  if (auto ok = CheckPortName(*port); !ok) return rd.Fail("scanner.port", ok.error().message);
  s.port = *port;
  s.serial.baud = 115200;
  if (auto ok = Serial(rd, j, "scanner", s.serial); !ok) return std::unexpected(ok.error());
  if (auto ok = rd.Read(j, "scanner", "rate_hz", s.rate_hz); !ok)
    return std::unexpected(ok.error());
  auto block = rd.OptionalInteger(j, "scanner", "block_frames", static_cast<int>(s.block_frames));
  auto avg = rd.OptionalInteger(j, "scanner", "averaging", s.averaging);
  auto timeout = rd.OptionalInteger(j, "scanner", "reply_timeout_ms", s.reply_timeout_ms);
  if (!block) return std::unexpected(block.error());
  if (!avg) return std::unexpected(avg.error());
  if (!timeout) return std::unexpected(timeout.error());
  if (*block < 1) return rd.Fail("scanner.block_frames", "must be >= 1");
  s.block_frames = static_cast<std::size_t>(*block);
  s.averaging = *avg;
  s.reply_timeout_ms = *timeout;
  if (!(s.rate_hz > 0.0)) return rd.Fail("scanner.rate_hz", "must be > 0");
  auto ch = rd.Member(j, "scanner", "channels");
  if (!ch) return std::unexpected(ch.error());
  auto map = Channels(
      rd, **ch, "scanner.channels",
      s.driver == ScannerKind::kSerialStreamer ? streamer::kMaxChannels : dsa3217::kChannels);
  if (!map) return std::unexpected(map.error());
  s.channels = *map;
  return s;
}

json AxisJson(const AxisConfig& a) {
  return {
      {"motor", a.motor},
      {"steps_per_degree", a.steps_per_degree},
      {"min_deg", a.min_deg},
      {"max_deg", a.max_deg},
      {"home_deg", a.home_deg},
      {"home_direction", a.home_direction == HomeDirection::kPositive ? "positive" : "negative"},
      {"speed_deg_s", a.speed_deg_s},
      {"accel_deg_s2", a.accel_deg_s2},
      {"backlash_deg", a.backlash_deg},
      {"approach", a.approach == ApproachSide::kFromAbove ? "from-above" : "from-below"},
      {"timeout_factor", a.timeout_factor},
      {"timeout_margin_s", a.timeout_margin_s},
      {"poll_interval_s", a.poll_interval_s},
      {"home_travel_deg", a.home_travel_deg}};
}

json ConversionJson(const ChannelConversion& c) {
  static constexpr const char* kKinds[] = {"identity", "linear", "ratiometric"};
  return {{"kind", kKinds[static_cast<int>(c.kind)]},
          {"gain", c.gain},
          {"offset", c.offset},
          {"p_min_pa", c.p_min_pa},
          {"p_max_pa", c.p_max_pa},
          {"low_fraction", c.low_fraction},
          {"high_fraction", c.high_fraction},
          {"nominal_supply_v", c.nominal_supply}};
}

json SerialJson(const SerialSettings& s) {
  return {{"baud", s.baud},
          {"data_bits", s.data_bits},
          {"parity", std::string(1, s.parity)},
          {"stop_bits", s.stop_bits},
          {"exclusive", s.exclusive}};
}

}  // namespace

std::string_view ToString(ControllerKind kind) {
  return kind == ControllerKind::kGrbl ? "grbl" : "vxm";
}
std::string_view ToString(ScannerKind kind) {
  return kind == ScannerKind::kSerialStreamer ? "streamer" : "dsa3217";
}

Status RigConfig::Validate() const {
  if (traverse.port.empty() || scanner.port.empty()) {
    return MakeError(ErrorCode::kInvalidArgument, "rig: traverse and scanner need ports");
  }
  if (auto ok = traverse.axes.Validate(); !ok) return ok;
  if (auto ok = scanner.channels.Validate(); !ok) return ok;
  if (!(ambient.pressure_pa > 0.0) || !(ambient.temperature_k > 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "rig: ambient pressure and temperature > 0");
  }
  return {};
}

Result<RigConfig> ParseRigConfig(std::string_view bytes, std::string_view source) {
  const Reader rd{std::string(source)};
  auto parsed = rd.ParseDocument(bytes, kSchema, kVersion, "rig configuration");
  if (!parsed) return std::unexpected(parsed.error());
  const json& doc = *parsed;
  if (auto ok = rd.OnlyKnown(
          doc, "", {"schema", "schema_version", "name", "traverse", "scanner", "ambient"});
      !ok) {
    return std::unexpected(ok.error());
  }
  RigConfig c;
  c.name = rd.OptionalString(doc, "name");
  auto tj = rd.Member(doc, "", "traverse");
  auto sj = rd.Member(doc, "", "scanner");
  if (!tj) return std::unexpected(tj.error());
  if (!sj) return std::unexpected(sj.error());
  auto t = Traverse(rd, **tj);
  if (!t) return std::unexpected(t.error());
  c.traverse = *t;
  auto s = Scanner(rd, **sj);
  if (!s) return std::unexpected(s.error());
  c.scanner = *s;
  if (doc.contains("ambient")) {
    const json& a = doc["ambient"];
    for (auto [slot, key] :
         {std::pair{&c.ambient.pressure_pa, "pressure_pa"},
          std::pair{&c.ambient.temperature_k, "temperature_k"},
          std::pair{&c.ambient.relative_humidity_pct, "relative_humidity_pct"}}) {
      if (auto ok = rd.Read(a, "ambient", key, *slot); !ok) return std::unexpected(ok.error());
    }
  }
  if (auto ok = c.Validate(); !ok) return rd.Fail("rig", ok.error().message);
  return c;
}

Result<RigConfig> ReadRigConfig(const std::filesystem::path& path) {
  auto bytes = ReadFileBytes(path, kMaxJsonDocumentBytes);
  if (!bytes) return std::unexpected(bytes.error());
  return ParseRigConfig(*bytes, path.string());
}

std::string WriteRigConfig(const RigConfig& c) {
  json channels = json::object();
  for (int r = 0; r < kChannelRoleCount; ++r) {
    if (!c.scanner.channels.channel[r]) continue;
    channels[std::string(ToString(static_cast<ChannelRole>(r)))] = {
        {"channel", *c.scanner.channels.channel[r]},
        {"conversion", ConversionJson(c.scanner.channels.conversion[r])}};
  }
  const TraverseKinematics& k = c.traverse.axes.kinematics;
  json traverse = SerialJson(c.traverse.serial);
  traverse.update(
      {{"controller", std::string(ToString(c.traverse.controller))},
       {"port", c.traverse.port},
       {"reply_timeout_ms", c.traverse.reply_timeout_ms},
       {"kinematics",
        {{"order", std::string(ToString(k.order))},
         {"pitch_sign", k.pitch_sign},
         {"yaw_sign", k.yaw_sign},
         {"pitch_zero_deg", k.pitch_zero_deg},
         {"yaw_zero_deg", k.yaw_zero_deg}}},
       {"axes",
        {{"pitch", AxisJson(c.traverse.axes.pitch)}, {"yaw", AxisJson(c.traverse.axes.yaw)}}}});
  json scanner = SerialJson(c.scanner.serial);
  scanner.update({{"driver", std::string(ToString(c.scanner.driver))},
                  {"port", c.scanner.port},
                  {"rate_hz", c.scanner.rate_hz},
                  {"block_frames", c.scanner.block_frames},
                  {"averaging", c.scanner.averaging},
                  {"reply_timeout_ms", c.scanner.reply_timeout_ms},
                  {"channels", channels}});
  const json doc = {{"schema", kSchema},
                    {"schema_version", kVersion},
                    {"name", c.name},
                    {"traverse", traverse},
                    {"scanner", scanner},
                    {"ambient",
                     {{"pressure_pa", c.ambient.pressure_pa},
                      {"temperature_k", c.ambient.temperature_k},
                      {"relative_humidity_pct", c.ambient.relative_humidity_pct}}}};
  return doc.dump(2) + "\n";
}

}  // namespace probecal::traverse
