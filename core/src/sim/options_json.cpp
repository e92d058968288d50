// ParseSimulationOptions: the scenario file (options.hpp) into FlightSimulationOptions.
#include <string>

#include "probecal/core/json_reader.hpp"
#include "probecal/core/sim/options.hpp"

namespace probecal::sim {
namespace {

using json_support::json;
using json_support::Reader;

#define PROBECAL_CONCAT_INNER(a, b) a##b
#define PROBECAL_CONCAT(a, b) PROBECAL_CONCAT_INNER(a, b)
#define PROBECAL_TRY_NAMED(expr, name)          \
  do {                                          \
    if (auto name = (expr); !name) return name; \
  } while (false)
#define PROBECAL_TRY(expr) PROBECAL_TRY_NAMED(expr, PROBECAL_CONCAT(status_, __COUNTER__))

// A nested object member, or nullptr when absent.
Result<const json*> Object(const Reader& r, const json& obj, const std::string& path,
                           const char* key) {
  if (!obj.contains(key)) return nullptr;
  const json& v = obj[key];
  if (!v.is_object()) return r.Fail(path + key, "expected an object");
  return &v;
}

template <class E>
Status Enum(const Reader& r, const json& obj, const std::string& path, const char* key,
            std::initializer_list<std::pair<const char*, E>> names, E& slot) {
  if (!obj.contains(key)) return {};
  std::string all;
  if (obj[key].is_string()) {
    const std::string text = obj[key].get<std::string>();
    for (const auto& [name, value] : names) {
      if (text == name) {
        slot = value;
        return {};
      }
    }
  }
  for (const auto& [name, value] : names) all += std::string(all.empty() ? "" : ", ") + name;
  return r.Fail(path + key, "expected one of: " + all);
}

Status ReadClock(const Reader& r, const json& obj, const std::string& path, ClockOptions& c) {
  auto o = Object(r, obj, path, "clock");
  if (!o) return std::unexpected(o.error());
  if (*o == nullptr) return {};
  const std::string p = path + "clock";
  PROBECAL_TRY(r.OnlyKnown(**o, p, {"offset_s", "drift_ppm"}));
  PROBECAL_TRY(r.Read(**o, p, "offset_s", c.offset_s));
  PROBECAL_TRY(r.Read(**o, p, "drift_ppm", c.drift_ppm));
  return {};
}

Status ReadTrajectory(const Reader& r, const json& o, TrajectoryOptions& t) {
  const std::string p = "trajectory";
  PROBECAL_TRY(r.OnlyKnown(o, p,
                           {"kind",
                            "centre_lat_deg",
                            "centre_lon_deg",
                            "ground_altitude_msl_m",
                            "geoid_undulation_m",
                            "airspeed_mps",
                            "radius_m",
                            "turn",
                            "start_bearing_deg",
                            "altitude_agl_m",
                            "spiral_bottom_agl_m",
                            "spiral_top_agl_m",
                            "leg_length_m",
                            "leg_heading_deg",
                            "curvature_ramp_m",
                            "levels",
                            "climb_rate_mps",
                            "climb_ramp_s",
                            "airspeed_changes",
                            "airspeed_ramp_s"}));
  PROBECAL_TRY(Enum<TrajectoryKind>(r, o, p + ".", "kind",
                                    {{"orbit", TrajectoryKind::kOrbit},
                                     {"spiral", TrajectoryKind::kSpiral},
                                     {"racetrack", TrajectoryKind::kRacetrack},
                                     {"stepped-orbits", TrajectoryKind::kSteppedOrbits}},
                                    t.kind));
  PROBECAL_TRY(Enum<TurnDirection>(r, o, p + ".", "turn",
                                   {{"clockwise", TurnDirection::kClockwise},
                                    {"counterclockwise", TurnDirection::kCounterClockwise}},
                                   t.turn));
  for (auto [key, slot] : std::initializer_list<std::pair<const char*, double*>>{
           {"centre_lat_deg", &t.centre_lat_deg},
           {"centre_lon_deg", &t.centre_lon_deg},
           {"ground_altitude_msl_m", &t.ground_altitude_msl_m},
           {"geoid_undulation_m", &t.geoid_undulation_m},
           {"airspeed_mps", &t.airspeed_mps},
           {"airspeed_ramp_s", &t.airspeed_ramp_s},
           {"radius_m", &t.radius_m},
           {"start_bearing_deg", &t.start_bearing_deg},
           {"altitude_agl_m", &t.altitude_agl_m},
           {"spiral_bottom_agl_m", &t.spiral_bottom_agl_m},
           {"spiral_top_agl_m", &t.spiral_top_agl_m},
           {"leg_length_m", &t.leg_length_m},
           {"leg_heading_deg", &t.leg_heading_deg},
           {"curvature_ramp_m", &t.curvature_ramp_m},
           {"climb_rate_mps", &t.climb_rate_mps},
           {"climb_ramp_s", &t.climb_ramp_s}}) {
    PROBECAL_TRY(r.Read(o, p, key, *slot));
  }
  if (o.contains("levels")) {
    const json& levels = o["levels"];
    if (!levels.is_array()) return r.Fail(p + ".levels", "expected an array of objects");
    t.levels.clear();
    for (std::size_t i = 0; i < levels.size(); ++i) {
      const std::string lp = p + ".levels[" + std::to_string(i) + "]";
      PROBECAL_TRY(r.OnlyKnown(levels[i], lp, {"altitude_agl_m", "dwell_s"}));
      AltitudeLevel level;
      auto a = r.Number(levels[i], lp, "altitude_agl_m");
      if (!a) return std::unexpected(a.error());
      level.altitude_agl_m = *a;
      PROBECAL_TRY(r.Read(levels[i], lp, "dwell_s", level.dwell_s));
      t.levels.push_back(level);
    }
  }
  if (o.contains("airspeed_changes")) {
    const json& changes = o["airspeed_changes"];
    if (!changes.is_array()) return r.Fail(p + ".airspeed_changes", "expected an array of objects");
    t.airspeed_changes.clear();
    for (std::size_t i = 0; i < changes.size(); ++i) {
      const std::string cp = p + ".airspeed_changes[" + std::to_string(i) + "]";
      PROBECAL_TRY(r.OnlyKnown(changes[i], cp, {"time_s", "airspeed_mps"}));
      AirspeedChange c;
      auto time = r.Number(changes[i], cp, "time_s");
      if (!time) return std::unexpected(time.error());
      auto speed = r.Number(changes[i], cp, "airspeed_mps");
      if (!speed) return std::unexpected(speed.error());
      c.time_s = *time;
      c.airspeed_mps = *speed;
      t.airspeed_changes.push_back(c);
    }
  }
  return {};
}

Status ReadWind(const Reader& r, const json& o, WindOptions& w) {
  const std::string p = "wind";
  PROBECAL_TRY(
      r.OnlyKnown(o, p,
                  {"speed_mps", "from_direction_deg", "reference_height_m", "shear", "shear_per_s",
                   "shear_exponent", "veer_deg_per_m", "mean_vertical_mps", "turbulence"}));
  PROBECAL_TRY(Enum<ShearProfile>(
      r, o, p + ".", "shear",
      {{"linear", ShearProfile::kLinear}, {"power-law", ShearProfile::kPowerLaw}}, w.shear));
  for (auto [key, slot] : std::initializer_list<std::pair<const char*, double*>>{
           {"speed_mps", &w.speed_mps},
           {"from_direction_deg", &w.from_direction_deg},
           {"reference_height_m", &w.reference_height_m},
           {"shear_per_s", &w.shear_per_s},
           {"shear_exponent", &w.shear_exponent},
           {"veer_deg_per_m", &w.veer_deg_per_m},
           {"mean_vertical_mps", &w.mean_vertical_mps}}) {
    PROBECAL_TRY(r.Read(o, p, key, *slot));
  }
  auto to = Object(r, o, p + ".", "turbulence");
  if (!to) return std::unexpected(to.error());
  if (*to != nullptr) {
    const json& t = **to;
    const std::string tp = p + ".turbulence";
    TurbulenceOptions& u = w.turbulence;
    PROBECAL_TRY(
        r.OnlyKnown(t, tp,
                    {"enabled", "sigma_u_mps", "sigma_v_mps", "sigma_w_mps", "uw_covariance_m2_s2",
                     "integral_length_m", "min_wavelength_m", "shells", "directions_per_shell"}));
    PROBECAL_TRY(r.Read(t, tp, "enabled", u.enabled));
    for (auto [key, slot] : std::initializer_list<std::pair<const char*, double*>>{
             {"sigma_u_mps", &u.sigma_u_mps},
             {"sigma_v_mps", &u.sigma_v_mps},
             {"sigma_w_mps", &u.sigma_w_mps},
             {"uw_covariance_m2_s2", &u.uw_covariance_m2_s2},
             {"integral_length_m", &u.integral_length_m},
             {"min_wavelength_m", &u.min_wavelength_m}}) {
      PROBECAL_TRY(r.Read(t, tp, key, *slot));
    }
    PROBECAL_TRY(r.Read(t, tp, "shells", u.shells));
    PROBECAL_TRY(r.Read(t, tp, "directions_per_shell", u.directions_per_shell));
  }
  return {};
}

Status ReadAircraft(const Reader& r, const json& o, AircraftOptions& a) {
  const std::string p = "aircraft";
  PROBECAL_TRY(r.OnlyKnown(o, p,
                           {"trim_alpha_deg", "gust_response_s", "lever_arm_m", "probe_roll_deg",
                            "probe_pitch_deg", "probe_yaw_deg"}));
  for (auto [key, slot] : std::initializer_list<std::pair<const char*, double*>>{
           {"trim_alpha_deg", &a.trim_alpha_deg},
           {"gust_response_s", &a.gust_response_s},
           {"probe_roll_deg", &a.probe_roll_deg},
           {"probe_pitch_deg", &a.probe_pitch_deg},
           {"probe_yaw_deg", &a.probe_yaw_deg}}) {
    PROBECAL_TRY(r.Read(o, p, key, *slot));
  }
  if (o.contains("lever_arm_m")) {
    auto v = r.Numbers(o, p, "lever_arm_m");
    if (!v) return std::unexpected(v.error());
    if (v->size() != 3) return r.Fail(p + ".lever_arm_m", "expected [x, y, z] (3 numbers)");
    for (std::size_t i = 0; i < 3; ++i) a.lever_arm_m[i] = (*v)[i];
  }
  return {};
}

Status ReadSensors(const Reader& r, const json& o, SensorOptions& s) {
  const std::string p = "sensors";
  PROBECAL_TRY(r.OnlyKnown(o, p, {"noise", "probe_daq", "ins", "autopilot", "ptu", "sonic"}));
  PROBECAL_TRY(r.Read(o, p, "noise", s.noise));
  // One table per sensor: its numeric members, then its clock.
  struct Member {
    const char* key;
    double* slot;
  };
  auto read_sensor = [&](const char* name, std::initializer_list<Member> members,
                         ClockOptions& clock, std::initializer_list<std::string_view> extra,
                         auto&& more) -> Status {
    auto so = Object(r, o, p + ".", name);
    if (!so) return std::unexpected(so.error());
    if (*so == nullptr) return {};
    const json& obj = **so;
    const std::string sp = p + "." + name;
    for (const auto& [key, value] : obj.items()) {
      bool known = key == "clock";
      for (const Member& m : members) known = known || key == m.key;
      for (std::string_view e : extra) known = known || key == e;
      if (!known) return r.Fail(sp + "." + key, "unknown member");
    }
    for (const Member& m : members) PROBECAL_TRY(r.Read(obj, sp, m.key, *m.slot));
    PROBECAL_TRY(ReadClock(r, obj, sp + ".", clock));
    return more(obj, sp);
  };
  auto none = [](const json&, const std::string&) -> Status { return {}; };
  ProbeDaqOptions& d = s.probe_daq;
  PROBECAL_TRY(read_sensor(
      "probe_daq",
      {{"rate_hz", &d.rate_hz}, {"noise_pa", &d.noise_pa}, {"pneumatic_lag_s", &d.pneumatic_lag_s}},
      d.clock, {}, none));
  InsOptions& i = s.ins;
  PROBECAL_TRY(read_sensor("ins",
                           {{"rate_hz", &i.rate_hz},
                            {"velocity_noise_mps", &i.velocity_noise_mps},
                            {"pitch_roll_noise_deg", &i.pitch_roll_noise_deg},
                            {"heading_noise_deg", &i.heading_noise_deg},
                            {"rate_noise_rad_s", &i.rate_noise_rad_s},
                            {"position_noise_m", &i.position_noise_m}},
                           i.clock, {"gps_time"},
                           [&](const json& obj, const std::string& sp) -> Status {
                             return r.Read(obj, sp, "gps_time", i.gps_time);
                           }));
  AutopilotOptions& a = s.autopilot;
  PROBECAL_TRY(read_sensor(
      "autopilot",
      {{"attitude_rate_hz", &a.attitude_rate_hz},
       {"gps_rate_hz", &a.gps_rate_hz},
       {"gps_latency_min_s", &a.gps_latency_min_s},
       {"gps_latency_max_s", &a.gps_latency_max_s},
       {"airspeed_rate_hz", &a.airspeed_rate_hz},
       {"airspeed_sensor_rate_hz", &a.airspeed_sensor_rate_hz},
       {"airspeed_read_rate_error", &a.airspeed_read_rate_error},
       {"airspeed_read_jitter_s", &a.airspeed_read_jitter_s},
       {"baro_rate_hz", &a.baro_rate_hz},
       {"airspeed_lag_s", &a.airspeed_lag_s},
       {"pitot_behind_probe_m", &a.pitot_behind_probe_m},
       {"attitude_noise_deg", &a.attitude_noise_deg},
       {"gps_velocity_noise_mps", &a.gps_velocity_noise_mps},
       {"gps_position_noise_m", &a.gps_position_noise_m},
       {"airspeed_noise_mps", &a.airspeed_noise_mps},
       {"baro_noise_pa", &a.baro_noise_pa}},
      a.clock, {"airspeed_model"}, [&](const json& obj, const std::string& sp) -> Status {
        return Enum<AirspeedModel>(r, obj, sp + ".", "airspeed_model",
                                   {{"read-period-mean", AirspeedModel::kReadPeriodMean},
                                    {"instantaneous", AirspeedModel::kInstantaneous}},
                                   a.airspeed_model);
      }));
  PtuOptions& t = s.ptu;
  PROBECAL_TRY(read_sensor("ptu",
                           {{"rate_hz", &t.rate_hz},
                            {"sample_phase_s", &t.sample_phase_s},
                            {"temperature_response_s", &t.temperature_response_s},
                            {"humidity_response_s", &t.humidity_response_s},
                            {"pressure_noise_pa", &t.pressure_noise_pa},
                            {"temperature_noise_k", &t.temperature_noise_k},
                            {"humidity_noise_pct", &t.humidity_noise_pct}},
                           t.clock, {"satellites"},
                           [&](const json& obj, const std::string& sp) -> Status {
                             return r.Read(obj, sp, "satellites", t.satellites);
                           }));
  SonicOptions& n = s.sonic;
  PROBECAL_TRY(read_sensor("sonic",
                           {{"rate_hz", &n.rate_hz},
                            {"north_m", &n.north_m},
                            {"east_m", &n.east_m},
                            {"height_m", &n.height_m},
                            {"noise_mps", &n.noise_mps}},
                           n.clock, {"enabled"},
                           [&](const json& obj, const std::string& sp) -> Status {
                             return r.Read(obj, sp, "enabled", n.enabled);
                           }));
  return {};
}

}  // namespace

Result<FlightSimulationOptions> ParseSimulationOptions(const nlohmann::json& doc) {
  const Reader r("");
  FlightSimulationOptions out;
  if (!doc.is_object() || r.OptionalString(doc, "format") != "probecal.flight-simulation") {
    return r.Fail("format",
                  "not a probecal flight simulation (format != "
                  "probecal.flight-simulation)");
  }
  auto version = r.Integer(doc, "", "version");
  if (!version) return std::unexpected(version.error());
  if (*version != 1) {
    return r.Fail("version", "version " + std::to_string(*version) +
                                 " is not supported (this build reads version 1)");
  }
  if (auto s = r.OnlyKnown(
          doc, "",
          {"format", "version", "flight_id", "platform_name", "seed", "duration_s", "start_unix_s",
           "trajectory", "wind", "aircraft", "probe", "atmosphere", "sensors", "biases"});
      !s) {
    return std::unexpected(s.error());
  }
  if (doc.contains("flight_id")) {
    auto v = r.String(doc, "", "flight_id");
    if (!v) return std::unexpected(v.error());
    out.flight_id = *v;
  }
  if (doc.contains("platform_name")) {
    auto v = r.String(doc, "", "platform_name");
    if (!v) return std::unexpected(v.error());
    out.platform_name = *v;
  }
  if (doc.contains("seed")) {
    if (!doc["seed"].is_number_unsigned()) return r.Fail("seed", "expected an integer >= 0");
    out.seed = doc["seed"].get<std::uint64_t>();
  }
  auto status = [&]() -> Status {
    PROBECAL_TRY(r.Read(doc, "", "duration_s", out.duration_s));
    PROBECAL_TRY(r.Read(doc, "", "start_unix_s", out.start_unix_s));
    auto section = [&](const char* key, auto&& read) -> Status {
      auto o = Object(r, doc, "", key);
      if (!o) return std::unexpected(o.error());
      if (*o == nullptr) return {};
      return read(**o);
    };
    PROBECAL_TRY(
        section("trajectory", [&](const json& o) { return ReadTrajectory(r, o, out.trajectory); }));
    PROBECAL_TRY(section("wind", [&](const json& o) { return ReadWind(r, o, out.wind); }));
    PROBECAL_TRY(
        section("aircraft", [&](const json& o) { return ReadAircraft(r, o, out.aircraft); }));
    PROBECAL_TRY(section("probe", [&](const json& o) -> Status {
      PROBECAL_TRY(r.OnlyKnown(o, "probe", {"hole_angle_deg"}));
      return r.Read(o, "probe", "hole_angle_deg", out.probe.hole_angle_deg);
    }));
    PROBECAL_TRY(section("atmosphere", [&](const json& o) -> Status {
      AtmosphereOptions& a = out.atmosphere;
      PROBECAL_TRY(r.OnlyKnown(o, "atmosphere",
                               {"ground_pressure_pa", "ground_temperature_k", "lapse_rate_k_per_m",
                                "relative_humidity_pct", "humidity_gradient_pct_per_m"}));
      PROBECAL_TRY(r.Read(o, "atmosphere", "ground_pressure_pa", a.ground_pressure_pa));
      PROBECAL_TRY(r.Read(o, "atmosphere", "ground_temperature_k", a.ground_temperature_k));
      PROBECAL_TRY(r.Read(o, "atmosphere", "lapse_rate_k_per_m", a.lapse_rate_k_per_m));
      PROBECAL_TRY(r.Read(o, "atmosphere", "relative_humidity_pct", a.relative_humidity_pct));
      return r.Read(o, "atmosphere", "humidity_gradient_pct_per_m", a.humidity_gradient_pct_per_m);
    }));
    PROBECAL_TRY(section("sensors", [&](const json& o) { return ReadSensors(r, o, out.sensors); }));
    PROBECAL_TRY(section("biases", [&](const json& o) -> Status {
      BiasOptions& b = out.biases;
      PROBECAL_TRY(
          r.OnlyKnown(o, "biases", {"dtheta_deg", "dphi_deg", "dgamma_deg", "zeta", "dt_s"}));
      PROBECAL_TRY(r.Read(o, "biases", "dtheta_deg", b.dtheta_deg));
      PROBECAL_TRY(r.Read(o, "biases", "dphi_deg", b.dphi_deg));
      PROBECAL_TRY(r.Read(o, "biases", "dgamma_deg", b.dgamma_deg));
      PROBECAL_TRY(r.Read(o, "biases", "zeta", b.zeta));
      return r.Read(o, "biases", "dt_s", b.dt_s);
    }));
    return out.Validate();
  }();
  if (!status) return std::unexpected(status.error());
  return out;
}

}  // namespace probecal::sim
