// The internal state of the synthetic flight on its uniform grid (the INS sample instants, plus a
// margin before and after), and its interpolation for sensors sampling between grid points.
// Internal to core/src/sim.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include "probecal/core/sim/options.hpp"
#include "probecal/core/sim/synthetic_flight.hpp"
#include "probecal/core/sim/wind_field.hpp"

namespace probecal::sim::detail {

struct GridState {
  double step_s = 0.005;  // true seconds between grid points
  std::size_t pad = 0;    // grid points before the first INS sample (t = 0)
  std::size_t rows = 0;   // INS samples (truth rows)
  // Per grid point (size pad + rows + pad). Times are true seconds since the start t0.
  std::vector<double> t;
  std::vector<double> north, east, down;                        // CG, m from the centre
  std::vector<double> vn, ve, vd;                               // ground velocity
  std::vector<double> yaw_unwrapped, pitch, roll;               // rad
  std::vector<double> p, q, r;                                  // body rates
  std::vector<double> wind_n, wind_e, wind_d;                   // at the tip
  std::vector<double> alpha, beta, airspeed, dynamic_pressure;  // tip, probe axes
  std::vector<double> tip_pressure, tip_temperature, tip_humidity;
  std::vector<double> cg_pressure, cg_temperature, cg_humidity, cg_density;
  // Lagged sensor responses, integrated on the grid.
  std::vector<double> airspeed_lagged, dynamic_pressure_lagged;
  std::vector<double> ptu_temperature, ptu_humidity;

  [[nodiscard]] std::size_t size() const { return t.size(); }

  // Catmull-Rom interpolation of `v` at true time `t_s` (clamped to the grid).
  [[nodiscard]] double At(const std::vector<double>& v, double t_s) const {
    const double x = t_s / step_s + static_cast<double>(pad);
    const auto last = static_cast<double>(v.size() - 3);
    const double xc = std::fmin(std::fmax(x, 1.0), last);
    const auto i = static_cast<std::size_t>(xc);
    const double u = xc - static_cast<double>(i);
    const double p0 = v[i - 1], p1 = v[i], p2 = v[i + 1], p3 = v[i + 2];
    return p1 + 0.5 * u *
                    (p2 - p0 +
                     u * (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3 + u * (3.0 * (p1 - p2) + p3 - p0)));
  }
};

// Standard atmosphere of the options at a height above ground.
struct AirAt {
  double pressure_pa, temperature_k, humidity_pct, density;
};
AirAt Air(const AtmosphereOptions& atmosphere, double height_m);

// Flat-earth NED -> WGS84 (radii of curvature at the centre's latitude).
struct GeoPoint {
  double lat_deg, lon_deg;
};
GeoPoint ToGeodetic(const TrajectoryOptions& trajectory, double north_m, double east_m);
// Metres per degree of latitude and of longitude at the centre.
void MetresPerDegree(const TrajectoryOptions& trajectory, double& per_lat, double& per_lon);

// Fills the sensor streams and clocks of `flight` from the grid.
Status SampleSensors(const FlightSimulationOptions& options, const GridState& grid,
                     const WindField& field, SyntheticFlight& flight);

}  // namespace probecal::sim::detail
