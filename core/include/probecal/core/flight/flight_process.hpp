// The flight pipeline (paper 001 sections 2.4-2.5): read the streams of a FLIGHT.json, tie every
// stream's clock to the reference clock (the autopilot's, whose GPS ties it to UTC), resample
// onto one output time base, apply the probe calibration and compute the wind (Eq. 12).
//
//   LoadFlightStreams   files -> streams on their own clocks (errors name the file)
//   AlignFlight         clock offsets by cross-correlation of signals that do not repeat on an
//                       orbit (probe airspeed vs autopilot airspeed; INS vs GPS vertical velocity),
//                       then resampling: cubic for INS/autopilot/PTU, anti-aliased decimation
//                       for the 1 kHz probe pressures
//   ComputeFlightWind   calibration -> alpha, beta, q, U_r -> wind; the bias correction (issue 6)
//                       calls it again with corrected attitude, q scale and probe time shift
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "probecal/core/apply_calibration.hpp"
#include "probecal/core/error.hpp"
#include "probecal/core/flight/flight_config.hpp"
#include "probecal/core/flight/streams.hpp"
#include "probecal/core/probe_calibration.hpp"
#include "probecal/core/progress.hpp"

namespace probecal::flight {

struct FlightStreams {
  ProbeDaqSeries probe;
  InsSeries ins;
  AutopilotSeries autopilot;
  std::optional<PtuSeries> ptu;
  std::optional<SonicSeries> sonic;
  std::vector<std::string> notes;  // recoveries of the readers (skipped bytes, dropped rows)
};

Result<FlightStreams> LoadFlightStreams(const FlightConfig& config,
                                        const ProgressCallback& progress = {});

// How one stream's clock was tied to the reference clock: stream time + offset_s = reference.
struct ClockOffset {
  std::string stream;   // "probe_daq", "ins", "ptu"
  std::string method;   // "correlate", "utc", "fixed"
  std::string signals;  // what was correlated, e.g. "probe airspeed vs autopilot ARSP airspeed"
  double offset_s = 0.0;
  double lag_s = 0.0;  // the correlation peak relative to the guess
  double peak_correlation = 0.0;
  double second_peak_correlation = 0.0;
  double second_peak_lag_s = 0.0;
};

// The flight on the output time base (reference clock), ready for the wind equation.
struct AlignedFlight {
  double output_rate_hz = 200.0;
  double utc_minus_reference_s = 0.0;  // UTC (Unix s) = reference time + this
  std::vector<ClockOffset> offsets;
  std::vector<double> time_s;  // reference clock
  // INS at the output times.
  std::vector<double> yaw_deg, pitch_deg, roll_deg, p_rad_s, q_rad_s, r_rad_s;
  std::vector<double> lat_deg, lon_deg, alt_m, vn, ve, vd;
  // Probe hole pressures (Pa) anti-alias filtered, on a uniform grid of the DAQ clock at the
  // output rate starting at probe_t0_s, so a later time shift (bias correction) re-interpolates
  // without filtering again.
  double probe_t0_s = 0.0;
  std::vector<double> centre, right, left, down, up, reference_pa;
  // PTU at the output times (NaN when absent).
  std::vector<double> pressure_pa, temperature_k, relative_humidity_pct;
  [[nodiscard]] std::size_t size() const { return time_s.size(); }
};

Result<AlignedFlight> AlignFlight(const FlightConfig& config, const FlightStreams& streams,
                                  const ProbeCalibration& calibration,
                                  const ProgressCallback& progress = {});

// The biases of paper 000 Eqs. 7-11 (corrected = measured + delta; Q = zeta Q_m;
// U_m(t) = U_m(t_m + dt)). Zero biases = the uncorrected wind.
struct BiasParameters {
  double delta_theta_deg = 0.0;
  double delta_phi_deg = 0.0;
  double delta_gamma_deg = 0.0;
  double zeta = 1.0;
  double delta_t_s = 0.0;
};

// The probe's relative velocity U_r (probe axes) at the output times, its time base shifted by
// dt (paper 000 Eq. 11): the probe pressures re-interpolated, then the calibration applied. The
// first half of ComputeFlightWind; the bias correction starts from it.
Status ComputeProbeFlow(const AlignedFlight& aligned, const ProbeCalibration& calibration,
                        double delta_t_s, FlowSolution& flow, ApplySummary* summary = nullptr);

struct WindComputation {
  WindSeries wind;
  ApplySummary apply;
};

Result<WindComputation> ComputeFlightWind(const FlightConfig& config, const AlignedFlight& aligned,
                                          const ProbeCalibration& calibration,
                                          const BiasParameters& bias = {});

struct FlightProduct {
  WindComputation result;
  AlignedFlight aligned;
  std::vector<std::string> notes;
  double read_s = 0.0, align_s = 0.0, wind_s = 0.0;  // wall time per stage
};

// Load -> align -> wind, reporting progress per stage.
Result<FlightProduct> ProcessFlight(const FlightConfig& config, const ProbeCalibration& calibration,
                                    const ProgressCallback& progress = {});

}  // namespace probecal::flight
