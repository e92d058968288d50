#include "wind_variables.hpp"

namespace probecal::output::detail {

namespace {

using flight::WindSeries;

// Attitude: 3-2-1 Euler angles of the body w.r.t. NED (streams.hpp). Roll > 0 is right wing
// (starboard) down, pitch > 0 nose (fore) up, and yaw is the heading of the longitudinal axis
// clockwise from true north, which is CF's platform_orientation.
constexpr WindVariable kVariables[] = {
    {"time", "time_unix_s", kTimeUnits, "time", "time of the observation (UTC)", "",
     &WindSeries::time_unix_s, 6},
    {"lat", "lat_deg", "degrees_north", "latitude", "latitude (WGS84)", "", &WindSeries::lat_deg,
     7},
    {"lon", "lon_deg", "degrees_east", "longitude", "longitude (WGS84)", "", &WindSeries::lon_deg,
     7},
    {"altitude", "altitude_m", "m", "altitude", "altitude of the aircraft", "",
     &WindSeries::altitude_m, 3},
    {"eastward_wind", "eastward_wind_mps", "m s-1", "eastward_wind", "eastward wind component",
     "positive toward east", &WindSeries::eastward, 3},
    {"northward_wind", "northward_wind_mps", "m s-1", "northward_wind", "northward wind component",
     "positive toward north", &WindSeries::northward, 3},
    {"upward_air_velocity", "upward_air_velocity_mps", "m s-1", "upward_air_velocity",
     "vertical wind component", "positive upward", &WindSeries::upward, 3},
    {"wind_speed", "wind_speed_mps", "m s-1", "wind_speed", "horizontal wind speed", "",
     &WindSeries::speed, 3},
    {"wind_direction", "wind_from_direction_deg", "degree", "wind_from_direction",
     "wind direction (from which the wind blows)",
     "clockwise from true north; 90 degree is wind from the east", &WindSeries::from_direction_deg,
     3},
    {"air_temperature", "air_temperature_k", "K", "air_temperature", "air temperature", "",
     &WindSeries::air_temperature_k, 3},
    {"relative_humidity", "relative_humidity_pct", "%", "relative_humidity",
     "relative humidity over water", "", &WindSeries::relative_humidity_pct, 3},
    {"air_pressure", "air_pressure_pa", "Pa", "air_pressure", "static air pressure", "",
     &WindSeries::air_pressure_pa, 2},
    {"platform_roll", "platform_roll_deg", "degree", "platform_roll_starboard_down",
     "aircraft roll angle", "positive right wing (starboard) down", &WindSeries::roll_deg, 4},
    {"platform_pitch", "platform_pitch_deg", "degree", "platform_pitch_fore_up",
     "aircraft pitch angle", "positive nose (fore) up", &WindSeries::pitch_deg, 4},
    {"platform_yaw", "platform_yaw_deg", "degree", "platform_orientation",
     "aircraft heading (yaw angle)", "heading of the longitudinal axis, clockwise from true north",
     &WindSeries::yaw_deg, 4},
    {"platform_speed_wrt_air", "airspeed_mps", "m s-1", "platform_speed_wrt_air",
     "true airspeed from the five-hole probe", "", &WindSeries::airspeed_mps, 3},
    {"angle_of_attack", "angle_of_attack_deg", "degree", "", "angle of attack",
     "tan(alpha) = w/u of the probe velocity relative to the air in body axes; positive when the "
     "air arrives from below",
     &WindSeries::alpha_deg, 4},
    {"sideslip_angle", "sideslip_angle_deg", "degree", "", "sideslip angle",
     "tan(beta) = v/u of the probe velocity relative to the air in body axes; positive when the "
     "air arrives from starboard",
     &WindSeries::beta_deg, 4},
};

}  // namespace

std::span<const WindVariable> WindVariables() { return kVariables; }

}  // namespace probecal::output::detail
