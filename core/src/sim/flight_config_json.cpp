// FlightConfigJson: flight.json of a synthetic flight (flight_files.hpp).
#include "probecal/core/sim/flight_files.hpp"

namespace probecal::sim {

nlohmann::json FlightConfigJson(const SyntheticFlight& flight, const SyntheticFlightFiles& names) {
  using nlohmann::json;
  const FlightSimulationOptions& o = flight.options;
  json streams = {
      {"probe_daq", {{"file", names.probe_daq}, {"units", "Pa"}}},
      {"ins", {{"file", names.ins}, {"format", "vn300"}}},
      {"autopilot", {{"file", names.autopilot}, {"format", "dataflash"}}},
      {"ptu", {{"file", names.ptu}, {"format", "imet-xq"}}},
  };
  if (flight.sonic.size() > 0) streams["sonic"] = {{"file", names.sonic}, {"format", "sonic"}};
  const auto& r = o.aircraft.lever_arm_m;
  return json{
      {"schema", "probecal.flight"},
      {"schema_version", 1},
      {"flight_id", o.flight_id},
      {"platform_name", o.platform_name},
      {"calibration", {{"file", names.calibration}}},
      {"streams", streams},
      {"time_reference", "autopilot"},
      {"lever_arm_m", {r[0], r[1], r[2]}},
      {"probe_mounting_deg",
       {{"roll", o.aircraft.probe_roll_deg},
        {"pitch", o.aircraft.probe_pitch_deg},
        {"yaw", o.aircraft.probe_yaw_deg}}},
      {"output_rate_hz", o.sensors.ins.rate_hz},
      // The geometry a user knows: where the autopilot's pitot sits behind the probe tip.
      {"alignment",
       {{"probe_daq",
         {{"reference", {{"pitot_behind_probe_m", o.sensors.autopilot.pitot_behind_probe_m}}}}}}},
      // The site as a user knows it: the ground in the INS's datum (above the ellipsoid) and
      // the sonic mast's height.
      {"site",
       {{"ground_altitude_m", o.trajectory.ground_altitude_msl_m + o.trajectory.geoid_undulation_m},
        {"reference_height_m", o.sensors.sonic.height_m},
        {"geoid_undulation_m", o.trajectory.geoid_undulation_m}}},
      {"truth", names.truth},
  };
}

}  // namespace probecal::sim
