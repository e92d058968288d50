// truth.csv of a synthetic flight: the FlightTruth table with its clocks, biases and probe
// geometry, for the tests of later stages (time alignment, wind, bias correction).
//
// Format (version 1), UTF-8, LF line ends, numbers in shortest round-trip form (a read gives back
// the exact doubles that were written):
//     # probecal synthetic flight truth, version 1
//     # clock,<sensor>,<reading_at_start_s>,<offset_s>,<drift_ppm>      (one line per clock)
//     # biases,<dtheta_deg>,<dphi_deg>,<dgamma_deg>,<zeta>,<dt_s>
//     # lever_arm_m,<x>,<y>,<z>
//     # probe_mounting_deg,<roll>,<pitch>,<yaw>
//     time_unix_s,lat_deg,lon_deg,alt_msl_m,height_agl_m,wind_east,wind_north,wind_up,
//     roll_deg,pitch_deg,yaw_deg,p_rad_s,q_rad_s,r_rad_s,vn,ve,vd,alpha_deg,beta_deg,
//     airspeed_mps,dynamic_pressure_pa,static_pressure_pa,temperature_k,relative_humidity_pct
//     <one row per INS sample>
// Columns are located by name (order free, extra columns ignored); every column above is
// required. Units: SI, angles in degrees, wind in m/s ENU at the probe tip, velocities NED.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "probecal/core/error.hpp"
#include "probecal/core/sim/synthetic_flight.hpp"

namespace probecal::sim {

struct TruthFile {
  FlightTruth truth;
  std::vector<ClockTruth> clocks;
  BiasOptions biases;
  std::array<double, 3> lever_arm_m{0.0, 0.0, 0.0};
  std::array<double, 3> probe_mounting_deg{0.0, 0.0, 0.0};  // roll, pitch, yaw
};

std::string WriteTruthCsv(const SyntheticFlight& flight);

// Errors name the line (Error::line) and column.
Result<TruthFile> ReadTruthCsv(std::string_view bytes);

}  // namespace probecal::sim
