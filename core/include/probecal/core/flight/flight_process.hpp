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

#include <limits>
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

// A line between two clocks: to = from + offset_s + drift_ppm 1e-6 (from - centre_s).
struct LinearClock {
  double offset_s = 0.0;
  double drift_ppm = 0.0;
  double centre_s = 0.0;  // on the "from" clock
  [[nodiscard]] double Forward(double from) const {
    return from + offset_s + 1e-6 * drift_ppm * (from - centre_s);
  }
  [[nodiscard]] double Inverse(double to) const {
    const double k = 1e-6 * drift_ppm;
    return (to - offset_s + k * centre_s) / (1.0 + k);
  }
  [[nodiscard]] double OffsetAt(double from) const { return Forward(from) - from; }
};

// One independent estimate of a stream's clock (ClockOffset::estimates), at the same centre.
struct OffsetEstimate {
  std::string source;  // "autopilot airspeed", "wind triangle", "GPS time", "GPS velocity"
  double offset_s = 0.0;
  double uncertainty_s = std::numeric_limits<double>::quiet_NaN();
  double drift_ppm = 0.0;
  double drift_uncertainty_ppm = std::numeric_limits<double>::quiet_NaN();
  bool used = true;  // false: left out (it disagreed, or was only a check)
};

// How one stream's clock was tied to the reference clock: reference = stream + offset_s + drift
// (stream - centre_s). Uncertainties are one standard deviation; 0 for what was given (fixed).
struct ClockOffset {
  std::string stream;   // "probe_daq", "ins", "ptu"
  std::string method;   // "correlate", "utc", "fixed", "none"
  std::string signals;  // what was correlated, e.g. "probe airspeed vs autopilot ARSP airspeed"
  double offset_s = 0.0;
  double drift_ppm = 0.0;
  double centre_s = 0.0;  // stream clock
  double uncertainty_s = std::numeric_limits<double>::quiet_NaN();
  double drift_uncertainty_ppm = std::numeric_limits<double>::quiet_NaN();
  double lag_s = 0.0;  // the correlation peak relative to the guess; for "utc", the check's
                       // difference from the offset
  double peak_correlation = 0.0;
  double second_peak_correlation = 0.0;
  double second_peak_lag_s = 0.0;
  // probe_daq against the autopilot airspeed: the reference's modelled response (NaN: none).
  double reference_time_constant_s = std::numeric_limits<double>::quiet_NaN();
  double reference_time_constant_uncertainty_s = std::numeric_limits<double>::quiet_NaN();
  double reference_average_s = std::numeric_limits<double>::quiet_NaN();
  std::vector<OffsetEstimate> estimates;  // what was combined into offset_s (or checked)

  [[nodiscard]] LinearClock Clock() const { return {offset_s, drift_ppm, centre_s}; }
  [[nodiscard]] double ToReference(double stream_s) const { return Clock().Forward(stream_s); }
  [[nodiscard]] double ToStream(double reference_s) const { return Clock().Inverse(reference_s); }
  // The offset's standard deviation at a stream time (offset and drift uncertainties).
  [[nodiscard]] double UncertaintyAt(double stream_s) const;
  static ClockOffset Fixed(std::string stream, double offset_s, double drift_ppm = 0.0);
};

// The flight on the output time base (reference clock), ready for the wind equation.
struct AlignedFlight {
  double output_rate_hz = 200.0;
  // UTC (Unix s) = utc.Forward(reference time); utc_minus_reference_s is its offset at its centre.
  LinearClock utc;
  double utc_minus_reference_s = 0.0;
  double utc_uncertainty_s = std::numeric_limits<double>::quiet_NaN();
  std::vector<ClockOffset> offsets;
  std::vector<std::string> warnings;  // what the alignment found doubtful (named per stream)
  std::vector<double> time_s;         // reference clock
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
