// How one sensor clock maps onto another, estimated from samples (AlignFlight uses these). Pure
// functions: samples in, a fit with its uncertainty (1 sigma) or an error out. Every clock is a
// line: reference = stream + offset_s + drift_ppm 1e-6 (stream - centre_s).
//
//   EstimateUtcTie        the autopilot's boot clock against UTC from its GPS records. A record is
//                         stamped (TimeUS) some time after its fix, never before, so UTC - TimeUS
//                         lies on or below the true line: the line follows the upper envelope
//                         (the slope by least squares, the height by the largest residuals), not
//                         the median, which is late by the typical latency.
//   FitReferenceResponse  a stream's clock from a reference that sees the same quantity through
//                         its own response: the autopilot's airspeed (ARSP) as the mean over each
//                         read period P of the probe airspeed passed through a first-order lag
//                         tau (tubing, firmware filters), read on the stream clock through the
//                         line. Offset, drift and tau are estimated together; the scale and bias
//                         between the two airspeeds are free (fitted at every trial).
//   FitAirspeedTie        the probe's clock from the INS through the wind triangle: the probe's
//                         airspeed |U_r| against |G - W|, G the probe tip's ground velocity from
//                         the INS (V + L_IB (omega x r)) and W the wind, constant over windows
//                         and fitted (squared, the model is linear: |G|^2 = b x^2 + 2 G.W - |W|^2).
//                         It needs no autopilot airspeed and no attitude beyond the lever arm, so
//                         neither the reference's response nor the attitude biases enter; it
//                         sees the probe's clock wherever the airspeed changes while the wind
//                         does not (airspeed changes in calm air); gusts are noise to it.
//   FitVelocityTie        a stream's clock from velocities it shares with the reference: the INS
//                         NED velocity interpolated to the autopilot's GPS fix times, all three
//                         axes (an orbit's horizontal velocity turns all the time; its vertical
//                         velocity often does not change at all).
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <span>

#include "probecal/core/error.hpp"

namespace probecal::flight {

struct LinearClockFit {
  double offset_s = 0.0;  // reference - stream at stream time centre_s
  double drift_ppm = 0.0;
  double centre_s = 0.0;
  double offset_sigma_s = std::numeric_limits<double>::quiet_NaN();
  double drift_sigma_ppm = std::numeric_limits<double>::quiet_NaN();
  std::size_t samples = 0;  // the samples the fit used
};

// A crystal clock's drift is known to lie within tens of ppm: a fitted drift is combined with a
// prior N(0, prior_ppm^2) (its estimate shrunk towards 0 by sigma_p^2 / (sigma_p^2 + sigma^2), its
// sigma combined), so a short record's noisy slope does not tilt the clock more than it knows.
// A drift that was given (sigma 0) stays; prior_ppm <= 0 leaves the fit as it is.
void ApplyDriftPrior(LinearClockFit& fit, double prior_ppm);

// UTC - boot time of the autopilot: stream = boot clock, reference = UTC (Unix s). `fix` false
// entries (no 3-D fix) and non-finite values are skipped. The envelope's height is the largest
// residual among those not further above the median than six median absolute deviations (a
// record stamped early by a glitch), raised by the expected gap of the largest of n uniform
// latencies ((largest - smallest residual) / n). Errors with fewer than 3 usable records.
struct UtcTie {
  LinearClockFit line;      // UTC = boot + offset + drift (boot - centre)
  double median_latency_s;  // median of the records' stamps after the line (informative)
  double max_latency_s;     // largest of them (robust to the outliers above)
};
Result<UtcTie> EstimateUtcTie(std::span<const double> boot_s, std::span<const double> utc_s,
                              std::span<const int> status = {}, bool estimate_drift = true);

// What each reference record averages: nothing (the signal at its stamp), the signal since the
// previous record (ArduPilot's read-period mean: the driver returns the mean of the samples since
// its last read, and each read is logged; a gap longer than 1.5 median intervals counts as one
// median interval), or a fixed window ending at the stamp.
enum class ReferenceAverage { kNone, kSincePreviousRecord, kFixed };

struct ReferenceResponseOptions {
  ReferenceAverage average = ReferenceAverage::kNone;
  double average_s = 0.0;                 // kFixed: the window
  std::optional<double> time_constant_s;  // fixed tau; empty: estimated in [0, max]
  double max_time_constant_s = 2.0;
  std::optional<double> drift_ppm;  // fixed drift; empty: estimated in +-max_drift_ppm
  double max_drift_ppm = 500.0;
  // The reference's sensor this far behind the probe tip along the flight path (a pitot on the
  // wing or fuselage): it meets the air the probe met distance / airspeed earlier.
  double pitot_behind_probe_m = 0.0;
  // The offset is searched within +-this of the initial offset.
  double search_half_width_s = 1.0;
  [[nodiscard]] Status Validate() const;
};

struct ReferenceResponseFit {
  LinearClockFit clock;
  double time_constant_s = 0.0;
  double time_constant_sigma_s = std::numeric_limits<double>::quiet_NaN();
  bool time_constant_estimated = false;
  bool time_constant_at_bound = false;
  double average_s = 0.0;          // the median window the records averaged (0: none)
  double correlation = 0.0;        // of the reference with the modelled signal
  double residual_rms = 0.0;       // reference units
  double scale = 1.0, bias = 0.0;  // reference ~ bias + scale * model
  int evaluations = 0;
};

// x: the stream's signal on a uniform grid of its own clock (t0_s + k dt_s; NaN: invalid);
// ref_t, ref_y: the reference's records on the reference clock. initial_offset_s: an offset
// (reference - stream) within search_half_width_s of the answer, e.g. a plain correlation's.
Result<ReferenceResponseFit> FitReferenceResponse(double t0_s, double dt_s,
                                                  std::span<const double> x,
                                                  std::span<const double> ref_t,
                                                  std::span<const double> ref_y,
                                                  double initial_offset_s,
                                                  const ReferenceResponseOptions& options);

struct AirspeedTieFit {
  LinearClockFit clock;
  double residual_rms = 0.0;  // of |G|^2 (m^2/s^2) over the blocks
  double scale = 1.0;         // b: |U_r| true = sqrt(b) |U_r| probe (paper 000's zeta)
  int windows = 0;
  int evaluations = 0;
};

// x: the probe airspeed on its uniform grid (t0_s + k dt_s, DAQ clock; NaN invalid); t: reference
// times (increasing, uniform) with g_n, g_e, g_d the tip ground velocity there. The offset
// (reference - probe) is searched within +-search_half_width_s of initial_offset_s; the wind is
// constant over windows of window_s; the drift is estimated unless given.
Result<AirspeedTieFit> FitAirspeedTie(double t0_s, double dt_s, std::span<const double> x,
                                      std::span<const double> t, std::span<const double> g_n,
                                      std::span<const double> g_e, std::span<const double> g_d,
                                      double initial_offset_s, double search_half_width_s,
                                      std::optional<double> drift_ppm = std::nullopt,
                                      double window_s = 60.0);

struct VelocityTieFit {
  LinearClockFit clock;
  double residual_rms_mps = 0.0;  // per axis, after per-axis biases
  int evaluations = 0;
};

// ins_*: the stream (time on its clock, NED velocity); gps_*: the reference's velocities at
// their fix times on the reference clock. The offset is searched within +-search_half_width_s
// of initial_offset_s, then refined with the drift (unless drift_ppm is given).
Result<VelocityTieFit> FitVelocityTie(
    std::span<const double> ins_t, std::span<const double> ins_vn, std::span<const double> ins_ve,
    std::span<const double> ins_vd, std::span<const double> gps_t, std::span<const double> gps_vn,
    std::span<const double> gps_ve, std::span<const double> gps_vd, double initial_offset_s,
    double search_half_width_s, std::optional<double> drift_ppm = std::nullopt);

}  // namespace probecal::flight
