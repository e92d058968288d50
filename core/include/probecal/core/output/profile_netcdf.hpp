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
#include "probecal/core/frequency_response.hpp"
#include "probecal/core/profile/flight_profile.hpp"

namespace probecal::output {

Status WriteProfileNetcdf(const std::filesystem::path& path, const profile::FlightProfile& profile,
                          const flight::WindProvenance& provenance);

// The same rows as CSV (one per level, a header line naming each column with its unit).
std::string WriteProfileCsv(const profile::FlightProfile& profile);

// The spectra of u1, u2, u3 of every level as CSV (level, component, frequency, density), with
// the -5/3 reference line through the density at the geometric centre of the inertial band and,
// when the probe's measured frequency response is known, its power gain |H(f)|^2 (a second-order
// chain: 1 / ((1 - r^2)^2 + (2 zeta r)^2), r = f / f_n) so the user sees where the probe stops
// resolving the turbulence.
std::string WriteSpectraCsv(const profile::FlightProfile& profile, double inertial_lo_hz,
                            double inertial_hi_hz, const FrequencyResponse* response = nullptr);

}  // namespace probecal::output
