// Pieces shared by the staged and the joint solvers (not a public header): an evaluator that
// counts objective evaluations, and NLopt's bounded Nelder-Mead over a subset of the biases.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "probecal/core/bias/bias_correction.hpp"
#include "probecal/core/bias/objectives.hpp"

namespace probecal::bias::detail {

using Vector5 = std::array<double, kParameters>;
using Mask5 = std::array<bool, kParameters>;
using Matrix5 = Eigen::Matrix<double, kParameters, kParameters>;

enum class Kind { kConditioned, kVariance, kMeanVertical, kHighPass };
const char* Describe(Kind k);

// The objectives on the problem each needs: the mean objectives and the slow dt filters on a
// strided subset of the segment (options.max_samples), the fast dt filters on every sample of
// a central window (options.fine_window_s).
class Evaluator {
 public:
  Evaluator(const BiasProblem& problem, const BiasCorrectionOptions& options);
  // The objective at x; NaN when the wind could not be computed.
  double operator()(Kind kind, const Vector5& x);
  [[nodiscard]] int evaluations() const { return evaluations_; }
  // One wind evaluation on `problem`, the horizontal variance through each filter of `cutoffs`
  // (0: plain): per filter, blocks + 1 values in `out` (the whole, then each of `blocks`
  // consecutive parts).
  bool FilteredVariances(const BiasProblem& problem, const Vector5& x,
                         std::span<const double> cutoffs, std::size_t blocks, double* out);
  void Count() { ++evaluations_; }  // an evaluation made elsewhere (the joint cost)
  // The cutoff of Kind::kHighPass (0: the plain variance); starts at options.highpass_hz.
  void set_dt_cutoff(double hz) { dt_cutoff_hz_ = hz; }
  [[nodiscard]] double dt_cutoff() const { return dt_cutoff_hz_; }
  // The dt stage's estimate of its systematic error (the filter's bias), seconds.
  void set_dt_systematic(double s) { dt_systematic_s_ = s; }
  [[nodiscard]] double dt_systematic() const { return dt_systematic_s_; }
  void set_dt_scan_sigma(double s) { dt_scan_sigma_s_ = s; }
  [[nodiscard]] double dt_scan_sigma() const { return dt_scan_sigma_s_; }
  // The filters whose whole-range dt scan had a clear minimum (later scans near it use these).
  void set_dt_filters(std::vector<double> cutoffs) { dt_filters_ = std::move(cutoffs); }
  [[nodiscard]] const std::vector<double>& dt_filters() const { return dt_filters_; }
  // The dt of every filter whose whole-range scan had a minimum (the joint solve's starts).
  void set_dt_candidates(std::vector<double> dts) { dt_candidates_ = std::move(dts); }
  // The calibration's floor of each bias's uncertainty (BiasCorrectionSummary).
  void set_floor(const Vector5& floor) { floor_ = floor; }
  [[nodiscard]] const Vector5& floor() const { return floor_; }
  [[nodiscard]] const std::vector<double>& dt_candidates() const { return dt_candidates_; }
  [[nodiscard]] const Conditioning& conditioning() const { return conditioning_; }  // of coarse()
  [[nodiscard]] const BiasProblem& full() const { return full_; }
  [[nodiscard]] const BiasProblem& coarse() const { return coarse_; }
  [[nodiscard]] const BiasProblem& fine() const { return fine_; }
  // The fast filters' whole-range answer (NaN: none stood out), once they have been scanned.
  void set_fast_dt(double dt) {
    fast_dt_ = dt;
    fast_scanned_ = true;
  }
  [[nodiscard]] bool fast_scanned() const { return fast_scanned_; }
  [[nodiscard]] double fast_dt() const { return fast_dt_; }
  // coarse() for a filter cutoff up to a twentieth of its rate (and 0), else fine().
  [[nodiscard]] const BiasProblem& ProblemFor(double cutoff_hz) const;
  [[nodiscard]] const BiasCorrectionOptions& options() const { return options_; }

 private:
  const BiasProblem& full_;
  const BiasCorrectionOptions& options_;
  BiasProblem coarse_, fine_;
  Conditioning conditioning_;
  SegmentWind wind_;
  HighPassScratch scratch_;
  int evaluations_ = 0;
  double dt_cutoff_hz_ = 1.0;
  double dt_systematic_s_ = 0.0;
  double dt_scan_sigma_s_ = 0.0;
  std::vector<double> dt_filters_, dt_candidates_;
  Vector5 floor_{};
  double fast_dt_ = 0.0;
  bool fast_scanned_ = false;
};

struct Bounds {
  Vector5 lower, upper;
};
Bounds MakeBounds(const BiasCorrectionOptions& o);

// Minimises `kind` over the parameters `free` (indices into x), the others held; x is updated.
// Returns the stage's report; a parameter that ends within 0.1 % of the range of a bound is a
// warning. `step_scale` scales Nelder-Mead's first steps (later rounds start near the minimum).
StageReport Minimise(Evaluator& eval, Kind kind, const std::vector<int>& free, Vector5& x,
                     const Bounds& bounds, const std::string& name,
                     std::vector<std::string>& warnings, double step_scale = 1.0);

// A dt stage: a scan of dt, every candidate filter of the dt objective at once (0: the plain
// variance, Eq. 15, up to options.highpass_hz): the slow filters on coarse() over the whole
// range (whole_range) or +-0.5 s, the fast ones on fine() around the slow filters' answer; the
// filter whose minimum has the smallest predicted error (curvature of its scan there, effective
// sample size of its residual, distance from the fastest filter's answer) wins, and Nelder-Mead
// refines within one scan step. Frequency aware: in laminar flow the slow manoeuvres carry dt,
// in turbulence only the fast motion does.
StageReport RefineDeltaT(Evaluator& eval, Vector5& x, const Bounds& bounds, double step_s,
                         bool whole_range, std::vector<std::string>& warnings);

const char* ParameterName(int k);

// The joint method's residual groups and their noise (residual_noise.cpp): each residual is
// divided by its group's noise. The high-passed rows are every kHighPassStride-th sample.
inline constexpr std::size_t kHighPassStride = 2;
struct ResidualWeights {
  double highpass = 1.0, vertical = 1.0, delta_u = 1.0, delta_v = 1.0, variance = 1.0;
};
ResidualWeights NoiseWeights(Evaluator& eval, const Vector5& x, bool conditioned);

// The joint least-squares solve from x over the free parameters (the others held where x has
// them), from several dt starts (joint.cpp); fills a stage and warnings of `out`.
Status SolveJoint(Evaluator& eval, Vector5& x, const Bounds& bounds, const Mask5& free,
                  BiasCorrectionSummary& out);

// J^T J of the joint least squares at x (any method's solution), the residuals weighted by their
// noise there: the information the segment holds about each bias.
Matrix5 InformationAt(Evaluator& eval, const Vector5& x);

// The covariance of the free parameters from the information (the free block inverted on the
// subspace the data see): a parameter that leans on a direction the data do not see has an
// infinite sigma; a fixed one has 0.
struct CovarianceOfFree {
  Matrix5 covariance;
  std::array<double, kParameters> sigma{};
  // Each parameter's share of the directions the data do not see (sum of its squared components
  // in them): the one leaning most on them is the first to hold.
  std::array<double, kParameters> blind{};
};
CovarianceOfFree CovarianceFrom(const Matrix5& information, const Mask5& free);

// The covariance and sigma of `out` at x for the free parameters.
void CovarianceAt(Evaluator& eval, const Vector5& x, const Mask5& free, BiasCorrectionSummary& out);

// One staged round over the free parameters: dtheta on |<W>|, (zeta, dphi, dgamma) on the chosen
// objective, dt by RefineDeltaT (the whole range when whole_range); `step` scales the first
// Nelder-Mead steps.
void StagedRound(Evaluator& eval, Kind kind, Vector5& x, const Bounds& bounds, const Mask5& free,
                 double step, bool whole_range, BiasCorrectionSummary& out);

// The paper's literal order over the free parameters, twice: dt on the chosen objective, dtheta
// on |<W>|, (zeta, dphi, dgamma) on the chosen objective.
void PaperRounds(Evaluator& eval, Kind kind, Vector5& x, const Bounds& bounds, const Mask5& free,
                 BiasCorrectionSummary& out);

// Holds, one at a time, the free parameter leaning most on what the information at x does not
// see, at its null value (decision: not determined), until every free one is seen.
Status HoldBlind(Evaluator& eval, Vector5& x, Mask5& free, BiasCorrectionSummary& out);

// The significance gate (decisions.cpp): decides, parameter by parameter, whether the segment
// determines it (identifiable, away from its bounds, significant against its uncertainty) and
// re-estimates the ones kept with the others held at their null values, until every kept one
// passes. `parts`: the same correction on disjoint parts of the segment (every parameter free),
// whose spread the uncertainties take into account and against whose mean dt is checked.
// Fills out.parameters, decisions, sigma and covariance.
struct PartsEvidence {
  int count = 0;
  Vector5 spread{};  // standard deviation of the parts' estimates / sqrt(count)
  Vector5 mean{};
};
Status GateParameters(Evaluator& eval, Kind kind, Vector5 x, const Bounds& bounds,
                      const std::optional<PartsEvidence>& parts, BiasCorrectionSummary& out);

}  // namespace probecal::bias::detail
