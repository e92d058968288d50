// Pieces of the flight pipeline shared by its stages (not a public header).
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "probecal/core/flight/clock_estimation.hpp"
#include "probecal/core/flight/flight_process.hpp"

namespace probecal::flight {

// GPS time (seconds since 1980-01-06, no leap seconds) -> Unix seconds (UTC).
double GpsToUnix(double gps_s);

// The autopilot's boot clock against UTC (EstimateUtcTie over its GPS records, raised by the
// configured constant record latency); without GPS records the log's own value (no
// uncertainty); nullopt without any GPS time.
std::optional<UtcTie> TieAutopilotToUtc(const AutopilotSeries& autopilot,
                                        const AlignmentOptions& alignment);

// The GPS fixes on the reference clock: through the UTC tie where a record has a GPS time (the
// stamp's own latency removed), else its stamp minus the configured latency.
std::vector<double> GpsFixTimes(const AutopilotGps& gps, const std::optional<UtcTie>& tie,
                                double record_latency_s);

// Signals of one stream and the reference for CoarseLag: ref_x[k] on ref_t, sig_x[k] on sig_t.
struct CoarseSignals {
  std::span<const double> ref_t;
  std::vector<std::span<const double>> ref_x;
  double ref_gap_s = 1.0;
  std::span<const double> sig_t;
  std::vector<std::span<const double>> sig_x;
  double sig_gap_s = 1.0;
};

// The clock offset by cross-correlation on a uniform grid of `dt` (the guess: UTC or the user's;
// none: both records started together, the whole record searched), refined below a sample.
Result<ClockOffset> CoarseLag(std::string stream, std::string what, const CoarseSignals& signals,
                              std::optional<double> guess, const AlignmentOptions& alignment,
                              double dt);

// The INS clock: through its GPS time and the UTC tie (checked against the velocities), or the
// velocity tie (FitVelocityTie) from a coarse correlation.
Result<ClockOffset> AlignIns(const FlightConfig& config, const FlightStreams& streams,
                             const std::optional<UtcTie>& tie, double dt,
                             std::vector<std::string>& warnings);

// The probe DAQ's airspeed on the uniform grid t0 + k grid_dt of its clock.
struct ProbeSpeed {
  double t0 = 0.0, grid_dt = 0.0;
  std::span<const double> speed;
};

// The probe DAQ clock from its airspeed: against the autopilot's airspeed, with the reference's
// response (FitReferenceResponse), and against the INS through the wind triangle
// (FitAirspeedTie), the two combined by their uncertainties where they agree.
Result<ClockOffset> AlignProbe(const FlightConfig& config, const FlightStreams& streams,
                               const ClockOffset& ins_clock, const ProbeSpeed& probe, double dt,
                               std::vector<std::string>& warnings);

// |U_r| of the probe from the aligned flight's pressure grid (calibration conditions).
Result<std::vector<double>> ProbeAirspeed(const AlignedFlight& aligned,
                                          std::span<const double> grid,
                                          const ProbeCalibration& calibration);

// INS channels at aligned.time_s (stream time = clock.ToStream(reference time)).
Status ResampleIns(const InsSeries& ins, const ClockOffset& clock, AlignedFlight& aligned);

// PTU pressure, temperature and humidity at aligned.time_s (the PTU clock through `clock`).
Status ResamplePtu(const PtuSeries& ptu, const ClockOffset& clock, AlignedFlight& aligned);

// Probe pressures at the reference times shifted by dt (paper 000 Eq. 11).
Status ProbePressuresAt(const AlignedFlight& aligned, const ClockOffset& clock, double delta_t_s,
                        std::array<std::vector<double>, 6>& holes);

// The clock offset of `stream` in aligned.offsets (nullptr when absent).
const ClockOffset* FindOffset(const AlignedFlight& aligned, std::string_view stream);

}  // namespace probecal::flight
