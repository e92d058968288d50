// The in-flight bias correction of paper 000: find Delta-epsilon = {dtheta, dphi, dgamma, zeta,
// dt} (Eqs. 7-11) on a calibration segment of the flight so the wind no longer depends on the
// aircraft's direction of travel and has no mean vertical component.
//
// Methods (issue 6; numbers of a NumPy study there):
//   staged (default)  rounds of: dt by a scan over its whole range of the horizontal variance
//                     through several filters at once (plain Eq. 15 up to high-passed at
//                     3 Hz), keeping the filter with the smallest predicted error (in
//                     turbulence the slow gusts the airframe follows bias the plain variance;
//                     in laminar flow only the slow manoeuvres carry dt); dtheta on |<W>|
//                     (Eq. 16); (zeta, dphi, dgamma) on Eq. 14 (or Eq. 15). NLopt's bounded
//                     Nelder-Mead (LN_NELDERMEAD) refines every stage
//   paper             the paper's literal order (dt on Eq. 14 first, with the other biases still
//                     uncorrected; it runs away in dt on orbits), kept so users can see why
//   joint             one least-squares problem in Ceres over all five from one staged round, the
//                     residuals weighted by their noise (effective sample sizes from batch
//                     means), with the covariance of Delta-epsilon
// Bounds: angles +-10 deg (dphi +-3 deg by default: weakly identifiable on an orbit, it runs
// away and drags dtheta), zeta 0.8-1.25, |dt| <= 5 s. Too few direction changes are a warning;
// a segment that is too short or NaN-ridden is an error.
// A correction must never make a flight worse (issue 24): after the method, the significance
// gate (BiasCorrectionOptions::gate) keeps only the biases the segment determines, re-estimates
// them without the others, and reports the rest as not determined with the reason.
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "probecal/core/bias/bias_problem.hpp"
#include "probecal/core/bias/evidence.hpp"
#include "probecal/core/progress.hpp"

namespace probecal::bias {

enum class BiasMethod { kStaged, kPaperLiteral, kJoint };
enum class BiasObjective { kConditioned, kVariance };
std::string_view ToString(BiasMethod m);
std::string_view ToString(BiasObjective o);
Result<BiasMethod> ParseBiasMethod(std::string_view text);
Result<BiasObjective> ParseBiasObjective(std::string_view text);

struct BiasCorrectionOptions {
  BiasMethod method = BiasMethod::kStaged;
  BiasObjective objective = BiasObjective::kConditioned;
  // Seconds from the first sample of the aligned flight; empty: chosen automatically.
  std::optional<std::array<double, 2>> segment_s;
  double max_angle_deg = 10.0;
  double max_phi_deg = 3.0;
  double zeta_min = 0.8, zeta_max = 1.25;
  double max_abs_dt_s = 5.0;
  // The highest cutoff the dt stage tries (it tries 0, 0.02, 0.1, 0.3, 1 and 3 Hz below it):
  // in turbulence the airframe follows gusts up to ~1 Hz, and only faster motion is free of it.
  double highpass_hz = 3.0;
  double dt_scan_step_s = 0.05;  // the first two dt stages scan the whole range, later ones +-0.5 s
  // Speed: the mean objectives and the slow dt filters see every k-th sample of the segment,
  // k chosen so at most max_samples remain (0: every sample); filters above a twentieth of that
  // rate see every sample of a window of fine_window_s at the segment's centre (0: all of it).
  // The shift stays in full-rate time, so dt keeps its sub-sample resolution either way.
  std::size_t max_samples = 12000;
  double fine_window_s = 160.0;
  int rounds = 3;
  int max_evaluations_per_stage = 300;
  double min_segment_s = 60.0;
  int min_direction_changes = 4;  // sign changes of the conditioning velocity component
  // > 1: the segment is also split into this many disjoint parts, each corrected on its own;
  // the spread of their results is a second uncertainty (sigma_segments). 0 or 1: off.
  int spread_parts = 0;
  // The significance gate (issue 24): a bias is applied only where the segment determines it:
  // its uncertainty at most max_sigma (identifiable from the segment's geometry), not at a
  // bound, and at least min_significance uncertainties from its null value (0; zeta 1). The
  // others stay at their null value and are named with the reason; the kept ones are
  // re-estimated without them, and a kept one must also move the wind by min_effect_mps. false:
  // every estimate is applied.
  bool gate = true;
  // A bias whose effect on the wind (its value times the rms of dW/d(bias) over the segment) is
  // below this is not worth applying (m/s): a calibration's own angle errors leave such traces.
  double min_effect_mps = 0.005;
  double min_significance = 2.5;
  std::array<double, kParameters> max_sigma = {1.0, 1.0, 1.0, 0.03, 0.2};  // deg, 1, s

  [[nodiscard]] Status Validate() const;
};

struct StageReport {
  std::string name;       // "dt scan", "dtheta", "zeta, dphi, dgamma", "dt", "joint"
  std::string objective;  // "Eq. 14", "Eq. 15", "|<W>| (Eq. 16)", "high-passed variance"
  int evaluations = 0;
  double before = 0.0, after = 0.0;
};

struct SegmentReport {
  double t0_s = 0.0, t1_s = 0.0;   // seconds from the first aligned sample
  std::size_t begin = 0, end = 0;  // aligned sample indices
  std::string reason;
  int direction_changes = 0;
};

// Whether a bias was applied, and why not.
struct ParameterDecision {
  bool applied = true;
  std::string reason;  // empty when applied: "not determined by the segment (sigma 2.1 deg)", ...
  // The estimate it was judged on (the last round that judged it: with the parameters held
  // before it held), its uncertainty then and its significance.
  double estimate = 0.0;
  double sigma = std::numeric_limits<double>::quiet_NaN();
  double significance = std::numeric_limits<double>::quiet_NaN();  // |estimate - null| / sigma
};

struct BiasCorrectionSummary {
  // The biases applied: the determined ones re-estimated without the others, which stay at their
  // null values (decisions say which and why); `estimated` has every parameter free.
  BiasParameters parameters;
  BiasParameters estimated;
  std::array<ParameterDecision, kParameters> decisions;
  // Standard deviations from the covariance of the joint least squares at the solution (every
  // method; the residuals weighted by their noise), and the covariance itself.
  std::optional<std::array<double, kParameters>> sigma;
  std::array<std::array<double, kParameters>, kParameters> covariance{};
  // With spread_parts > 1: the results of the disjoint parts, and their standard deviation over
  // sqrt(parts) (the spread of one part's estimate, scaled to the whole segment).
  std::vector<BiasParameters> part_parameters;
  std::optional<std::array<double, kParameters>> sigma_segments;
  // What the calibration's own accuracy leaves of each bias (its cross-validation RMSE in alpha,
  // beta and the pressure coefficients: a constant angle error looks like an attitude bias, a q
  // error like zeta); combined in quadrature into every uncertainty. 0 where unknown.
  std::array<double, kParameters> calibration_floor{};
  // The dt stage's systematic error: how far the chosen filter's dt may be biased by motion the
  // airframe shares with the gusts (from its lower neighbour, a bias falling as 1/cutoff^2).
  double dt_systematic_s = 0.0;
  // The dt stage's own standard error of its last scan (curvature and effective sample size, or
  // the spread of its five parts, whichever is larger); NaN when no filter's scan had a minimum.
  double dt_scan_sigma_s = std::numeric_limits<double>::quiet_NaN();
  // The orbit frequency from the heading and the drop of the wind speed's peak there; empty
  // (with a note) when the segment is not an orbit.
  std::optional<OrbitPeakDrop> orbit_peak;
  std::string method, objective;
  std::string conditioning_axis;
  double objective_before = 0.0, objective_after = 0.0;  // the chosen objective (14 or 15)
  double mean_w_before = 0.0, mean_w_after = 0.0;        // m/s
  double highpass_variance_before = 0.0, highpass_variance_after = 0.0;
  SegmentReport segment;
  int iterations = 0;  // objective evaluations, all stages
  double elapsed_s = 0.0;
  std::vector<StageReport> stages;
  std::vector<std::string> warnings;
  std::vector<std::string> notes;
};

// Each parameter's reported uncertainty: the larger of sigma and sigma_segments (NaN if neither),
// for dt the largest of those and dt_scan_sigma_s, combined in quadrature with dt_systematic_s.
// A parameter that was not applied has the uncertainty it was judged on (what the data say of
// the bias that may remain), at most half its range.
std::array<double, kParameters> Uncertainty(const BiasCorrectionSummary& s);

// The calibration segment: options.segment_s, or the longest stretch of steady ground speed
// (no take-off, landing or loiter changes) with enough direction changes.
Result<SegmentReport> ChooseSegment(const flight::AlignedFlight& aligned,
                                    const BiasCorrectionOptions& options);

Result<BiasCorrectionSummary> EstimateBiases(const flight::FlightConfig& config,
                                             const flight::AlignedFlight& aligned,
                                             const ProbeCalibration& calibration,
                                             const BiasCorrectionOptions& options,
                                             const ProgressCallback& progress = {});

}  // namespace probecal::bias
