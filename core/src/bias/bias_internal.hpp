// Pieces shared by the staged and the joint solvers (not a public header): an evaluator that
// counts objective evaluations, and NLopt's bounded Nelder-Mead over a subset of the biases.
#pragma once

#include <array>
#include <span>
#include <string>
#include <vector>

#include "probecal/core/bias/bias_correction.hpp"
#include "probecal/core/bias/objectives.hpp"

namespace probecal::bias::detail {

using Vector5 = std::array<double, kParameters>;

enum class Kind { kConditioned, kVariance, kMeanVertical, kHighPass };
const char* Describe(Kind k);

class Evaluator {
 public:
  Evaluator(const BiasProblem& problem, const BiasCorrectionOptions& options);
  // The objective at x over the segment (or its first `limit` samples); NaN when the wind could
  // not be computed.
  double operator()(Kind kind, const Vector5& x, std::size_t limit = 0);
  [[nodiscard]] int evaluations() const { return evaluations_; }
  // One wind evaluation, the horizontal variance through each filter of `cutoffs` (0: plain).
  bool FilteredVariances(const Vector5& x, std::span<const double> cutoffs, double* out,
                         std::size_t limit = 0);
  void Count() { ++evaluations_; }  // an evaluation made elsewhere (the joint cost)
  // The cutoff of Kind::kHighPass (0: the plain variance); starts at options.highpass_hz.
  void set_dt_cutoff(double hz) { dt_cutoff_hz_ = hz; }
  [[nodiscard]] double dt_cutoff() const { return dt_cutoff_hz_; }
  // The dt stage's estimate of its systematic error (the filter's bias), seconds.
  void set_dt_systematic(double s) { dt_systematic_s_ = s; }
  [[nodiscard]] double dt_systematic() const { return dt_systematic_s_; }
  [[nodiscard]] const Conditioning& conditioning() const { return conditioning_; }
  [[nodiscard]] const BiasProblem& problem() const { return problem_; }
  [[nodiscard]] const BiasCorrectionOptions& options() const { return options_; }

 private:
  const BiasProblem& problem_;
  const BiasCorrectionOptions& options_;
  Conditioning conditioning_;
  SegmentWind wind_;
  HighPassScratch scratch_;
  int evaluations_ = 0;
  double dt_cutoff_hz_ = 1.0;
  double dt_systematic_s_ = 0.0;
};

struct Bounds {
  Vector5 lower, upper;
};
Bounds MakeBounds(const BiasCorrectionOptions& o);

// Minimises `kind` over the parameters `free` (indices into x), the others held; x is updated.
// Returns the stage's report; `at_bound` lists parameters that ended within 0.1 % of the range
// of a bound.
StageReport Minimise(Evaluator& eval, Kind kind, const std::vector<int>& free, Vector5& x,
                     const Bounds& bounds, const std::string& name,
                     std::vector<std::string>& warnings, std::size_t limit = 0);

// A dt stage: a scan of dt over its whole range, every candidate filter of the dt objective at
// once (0: the plain variance, Eq. 15, up to options.highpass_hz); the filter whose minimum has
// the smallest predicted standard error (curvature of its scan there, effective sample size of
// its residual) wins, and Nelder-Mead refines within one scan step. Frequency aware: in laminar
// flow the slow manoeuvres carry dt, in turbulence only the fast motion does.
StageReport RefineDeltaT(Evaluator& eval, Vector5& x, const Bounds& bounds, double step_s,
                         std::vector<std::string>& warnings);

const char* ParameterName(int k);

// The joint least-squares solve from x (joint.cpp); fills the covariance, sigma, a stage and
// warnings of `out`.
Status SolveJoint(Evaluator& eval, Vector5& x, const Bounds& bounds, BiasCorrectionSummary& out);

// The covariance and sigma of `out` from the joint least squares' Gauss-Newton Hessian at x
// (any method's solution), weighted by the noise of its residuals there.
void CovarianceAt(Evaluator& eval, const Vector5& x, BiasCorrectionSummary& out);

}  // namespace probecal::bias::detail
