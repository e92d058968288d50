// The boundary-layer profile of a flight as CF-1.8 NetCDF (issue 7): featureType "profile" (CF's
// name for a vertical profile; the "vertical_profile" is not a CF feature type), one
// row per level on the dimension `level` (loiter levels and profile slabs in the order flown)
// and the trend over repeated visits on `trend`. Variables carry units, standard_name where CF
// has one (wind_speed, wind_from_direction, upward_air_velocity, humidity_mixing_ratio,
// altitude, time) and long_name everywhere; global attributes name the probe, calibration,
// corrections and software like the wind file. Written to a temporary file renamed over the
// target only when everything succeeded.
#pragma once

#include <filesystem>
#include <string>

#include "probecal/core/flight/streams.hpp"
#include "probecal/core/profile/flight_profile.hpp"

namespace probecal::output {

Status WriteProfileNetcdf(const std::filesystem::path& path, const profile::FlightProfile& profile,
                          const flight::WindProvenance& provenance);

// The same rows as CSV (one per level, a header line naming each column with its unit).
std::string WriteProfileCsv(const profile::FlightProfile& profile);

}  // namespace probecal::output
