// The synthetic flight: a UAS flying a known trajectory through a known wind field, seen by every
// sensor of the BLUECAT5 package (paper 001 section 2) at its own rate on its own clock, with the
// biases of paper 000 (Eqs. 7-11) optionally injected. It is the test bed of the wind pipeline
// and of the bias correction: the truth says what every stage must recover.
//
// Conventions (flight/streams.hpp): NED, body x forward / y starboard / z down, 3-2-1 yaw, pitch,
// roll, U_r = U_S - U. Kinematics: see core/src/sim/airframe.hpp. At the probe tip,
//     U_r = V_g + L_IB (omega x r) - U(tip)   (NED),   then body axes, then probe axes,
// so the wind equation U = V_g + L_IB (omega x r) - L_IB L_BP L_BA U_r closes exactly on the truth
// (L_BP the probe mounting). q is the compressible impact pressure of |U_r| (what
// atmosphere::AirspeedFromDynamicPressure inverts), with the moist-air density of the local
// standard atmosphere.
//
// Biases: the attitude biases live in the INS angles (the INS writes theta - dtheta, phi - dphi,
// yaw - dgamma), not in the probe mounting, because paper 000's correction adds dtheta, dphi,
// dgamma to the INS Euler angles before L_IB is built: an INS offset is undone exactly by that
// correction, whereas a mounting rotation is a different rotation (the two agree only to first
// order in level flight). The INS rates, velocity and position stay unbiased; the autopilot's
// own attitude (ATT) is unbiased. zeta divides the probe's hole pressures against static; dt
// shifts the probe's samples in time (the DAQ sample stamped t + dt holds the flow of time t).
//
// Clocks (ClockTruth): a sensor clock reads `reading_at_start_s` at the true start t0 and runs at
// 1 + drift_ppm 1e-6, so sensor_time = reading_at_start_s + (1 + drift) (t - t0); offset_s is
// sensor time minus true Unix time at t0. The PTU stamps floor(its UTC clock) (whole seconds).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "probecal/core/error.hpp"
#include "probecal/core/flight/streams.hpp"
#include "probecal/core/progress.hpp"
#include "probecal/core/sim/options.hpp"

namespace probecal::sim {

// The truth, one row per INS sample, on the true time base.
struct FlightTruth {
  std::vector<double> time_unix_s;
  std::vector<double> lat_deg, lon_deg, alt_msl_m, height_agl_m;  // the CG
  std::vector<double> wind_east, wind_north, wind_up;             // the field at the probe tip
  std::vector<double> roll_deg, pitch_deg, yaw_deg;               // true attitude
  std::vector<double> p_rad_s, q_rad_s, r_rad_s;                  // true body rates
  std::vector<double> vn, ve, vd;                                 // ground velocity of the CG
  std::vector<double> alpha_deg, beta_deg;                        // at the tip, probe axes
  std::vector<double> airspeed_mps, dynamic_pressure_pa;          // |U_r| and q at the tip
  std::vector<double> static_pressure_pa, temperature_k, relative_humidity_pct;  // at the tip
  [[nodiscard]] std::size_t size() const { return time_unix_s.size(); }
};

struct ClockTruth {
  std::string sensor;  // "probe_daq", "ins", "ins_gps", "autopilot", "ptu", "sonic"
  double reading_at_start_s = 0.0;
  double offset_s = 0.0;  // sensor time - true Unix time at t0
  double drift_ppm = 0.0;
};

struct SyntheticFlight {
  FlightSimulationOptions options;  // as simulated (includes the injected biases)
  FlightTruth truth;
  std::vector<ClockTruth> clocks;
  flight::ProbeDaqSeries probe_daq;
  flight::InsSeries ins;
  flight::AutopilotSeries autopilot;
  flight::PtuSeries ptu;
  flight::SonicSeries sonic;

  [[nodiscard]] const ClockTruth* Clock(std::string_view sensor) const;
};

// Deterministic for options.seed. Cancellable through `progress` (ErrorCode::kCancelled).
Result<SyntheticFlight> SimulateFlight(const FlightSimulationOptions& options,
                                       const ProgressCallback& progress = {});

}  // namespace probecal::sim
