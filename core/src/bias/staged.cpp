// The evaluator, NLopt's bounded Nelder-Mead and the staged round (bias_internal.hpp); the dt
// stage is in dt_stage.cpp.
#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "bias_internal.hpp"

namespace probecal::bias::detail {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Nelder-Mead's first steps and the tolerances it stops at, per parameter.
constexpr Vector5 kStep = {0.5, 0.5, 0.5, 0.01, 0.05};
constexpr Vector5 kTolerance = {1e-3, 1e-3, 1e-3, 1e-5, 1e-4};

// The coarse problem: every k-th sample so at most max_samples remain.
BiasProblem Coarse(const BiasProblem& p, std::size_t max_samples) {
  const std::size_t stride = max_samples > 0 ? (p.size() + max_samples - 1) / max_samples : 1;
  return p.Subset(0, p.size(), stride);
}

// The fine problem: every sample of the central window.
BiasProblem Fine(const BiasProblem& p, double window_s) {
  const auto count = static_cast<std::size_t>(window_s * p.rate_hz());
  if (window_s <= 0.0 || count >= p.size()) return p.Subset(0, p.size(), 1);
  return p.Subset((p.size() - count) / 2, count, 1);
}

struct Trampoline {
  Evaluator* eval;
  Kind kind;
  const std::vector<int>* free;
  Vector5 x;
};

double Objective(unsigned n, const double* y, double* /*grad*/, void* data) {
  auto* t = static_cast<Trampoline*>(data);
  for (unsigned i = 0; i < n; ++i) t->x[static_cast<std::size_t>((*t->free)[i])] = y[i];
  const double v = (*t->eval)(t->kind, t->x);
  // Nelder-Mead must not see a NaN: a point where the wind cannot be computed is "very bad".
  return std::isfinite(v) ? v : std::numeric_limits<double>::max();
}

}  // namespace

const char* Describe(Kind k) {
  switch (k) {
    case Kind::kConditioned:
      return "Eq. 14 (conditioned means)";
    case Kind::kVariance:
      return "Eq. 15 (variance)";
    case Kind::kMeanVertical:
      return "|<W>| (Eq. 16)";
    case Kind::kHighPass:
      return "high-passed horizontal variance";
  }
  return "";
}

const char* ParameterName(int k) {
  static const char* names[] = {"dtheta", "dphi", "dgamma", "zeta", "dt"};
  return names[k];
}

Evaluator::Evaluator(const BiasProblem& problem, const BiasCorrectionOptions& options)
    : full_(problem),
      options_(options),
      coarse_(Coarse(problem, options.max_samples)),
      fine_(Fine(problem, options.fine_window_s)),
      conditioning_(ChooseConditioning(coarse_.aircraft_east(), coarse_.aircraft_north())),
      dt_cutoff_hz_(options.highpass_hz) {}

const BiasProblem& Evaluator::ProblemFor(double cutoff_hz) const {
  return cutoff_hz <= coarse_.rate_hz() / 20.0 ? coarse_ : fine_;
}

double Evaluator::operator()(Kind kind, const Vector5& x) {
  ++evaluations_;
  const BiasProblem& p = kind == Kind::kHighPass ? ProblemFor(dt_cutoff_hz_) : coarse_;
  if (!p.Evaluate(FromArray(x), wind_)) return kNaN;
  switch (kind) {
    case Kind::kConditioned:
      return ConditionedObjective(wind_, conditioning_).objective();
    case Kind::kVariance:
      return VarianceObjective(wind_);
    case Kind::kMeanVertical: {
      const double w = MeanVertical(wind_);
      return w * w;
    }
    case Kind::kHighPass:
      return HighPassVariance(wind_, p.rate_hz(), dt_cutoff_hz_, scratch_);
  }
  return kNaN;
}

Bounds MakeBounds(const BiasCorrectionOptions& o) {
  Bounds b;
  b.lower = {-o.max_angle_deg, -o.max_phi_deg, -o.max_angle_deg, o.zeta_min, -o.max_abs_dt_s};
  b.upper = {o.max_angle_deg, o.max_phi_deg, o.max_angle_deg, o.zeta_max, o.max_abs_dt_s};
  return b;
}

StageReport Minimise(Evaluator& eval, Kind kind, const std::vector<int>& free, Vector5& x,
                     const Bounds& bounds, const std::string& name,
                     std::vector<std::string>& warnings, double step_scale) {
  StageReport report;
  report.name = name;
  report.objective = Describe(kind);
  const int start = eval.evaluations();
  report.before = eval(kind, x);
  const auto n = static_cast<unsigned>(free.size());
  nlopt::opt opt(nlopt::LN_NELDERMEAD, n);
  std::vector<double> lo(n), hi(n), y(n), step(n), tol(n);
  for (unsigned i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(free[i]);
    lo[i] = bounds.lower[k];
    hi[i] = bounds.upper[k];
    y[i] = std::clamp(x[k], lo[i], hi[i]);
    step[i] = std::min(kStep[k] * step_scale, 0.25 * (hi[i] - lo[i]));
    tol[i] = kTolerance[k];
  }
  Trampoline t{&eval, kind, &free, x};
  double best = kNaN;
  try {
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    opt.set_initial_step(step);
    opt.set_xtol_abs(tol);
    opt.set_ftol_rel(1e-12);
    opt.set_maxeval(eval.options().max_evaluations_per_stage);
    opt.set_min_objective(Objective, &t);
    const nlopt::result r = opt.optimize(y, best);
    if (r == nlopt::MAXEVAL_REACHED) {
      warnings.push_back(name + ": Nelder-Mead stopped at its evaluation limit (" +
                         std::to_string(eval.options().max_evaluations_per_stage) + ")");
    }
  } catch (const std::exception& e) {
    // NLopt reports a roundoff limit or a failure by exception; keep the best point it had.
    warnings.push_back(name + ": Nelder-Mead ended early (" + e.what() + ")");
  }
  for (unsigned i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(free[i]);
    x[k] = y[i];
    const double margin = 1e-3 * (hi[i] - lo[i]);
    if (y[i] <= lo[i] + margin || y[i] >= hi[i] - margin) {
      warnings.push_back(name + ": " + ParameterName(free[i]) + " ended at its bound (" +
                         std::to_string(y[i]) + ")");
    }
  }
  report.after = eval(kind, x);
  report.evaluations = eval.evaluations() - start;
  return report;
}

bool Evaluator::FilteredVariances(const BiasProblem& problem, const Vector5& x,
                                  std::span<const double> cutoffs, std::size_t blocks,
                                  double* out) {
  ++evaluations_;
  if (!problem.Evaluate(FromArray(x), wind_)) return false;
  const double rate = problem.rate_hz();
  for (std::size_t c = 0; c < cutoffs.size(); ++c) {
    double* o = out + c * (blocks + 1);
    FilterForDeltaT(wind_.east, rate, cutoffs[c], scratch_.east);
    FilterForDeltaT(wind_.north, rate, cutoffs[c], scratch_.north);
    const std::size_t edge = FilterEdge(rate, cutoffs[c]);
    const std::size_t first = edge, last = wind_.size() > edge ? wind_.size() - edge : 0;
    if (last <= first + blocks) return false;
    // Sums of squares (the filtered series has a zero mean) over the whole and each block.
    std::fill(o, o + blocks + 1, 0.0);
    std::vector<std::size_t> counts(blocks + 1, 0);
    const std::size_t span = last - first;
    for (std::size_t i = first; i < last; ++i) {
      const double e = scratch_.east[i], n = scratch_.north[i];
      if (!std::isfinite(e) || !std::isfinite(n)) continue;
      const double v = e * e + n * n;
      const std::size_t b = 1 + (i - first) * blocks / span;
      o[0] += v;
      o[b] += v;
      ++counts[0];
      ++counts[b];
    }
    for (std::size_t b = 0; b <= blocks; ++b) {
      o[b] = counts[b] > 1 ? o[b] / static_cast<double>(counts[b]) : kNaN;
    }
  }
  return true;
}

void StagedRound(Evaluator& eval, Kind kind, Vector5& x, const Bounds& bounds, const Mask5& free,
                 double step, bool whole_range, BiasCorrectionSummary& out) {
  if (free[kDeltaTheta]) {
    out.stages.push_back(Minimise(eval, Kind::kMeanVertical, {kDeltaTheta}, x, bounds, "dtheta",
                                  out.warnings, step));
  }
  std::vector<int> horizontal;
  for (int k : {kZeta, kDeltaPhi, kDeltaGamma}) {
    if (free[static_cast<std::size_t>(k)]) horizontal.push_back(k);
  }
  if (!horizontal.empty()) {
    std::string name;
    for (int k : horizontal) name += std::string(name.empty() ? "" : ", ") + ParameterName(k);
    out.stages.push_back(Minimise(eval, kind, horizontal, x, bounds, name, out.warnings, step));
  }
  if (free[kDeltaT]) {
    out.stages.push_back(
        RefineDeltaT(eval, x, bounds, eval.options().dt_scan_step_s, whole_range, out.warnings));
  }
}

void PaperRounds(Evaluator& eval, Kind kind, Vector5& x, const Bounds& bounds, const Mask5& free,
                 BiasCorrectionSummary& out) {
  std::vector<int> horizontal;
  for (int k : {kZeta, kDeltaPhi, kDeltaGamma}) {
    if (free[static_cast<std::size_t>(k)]) horizontal.push_back(k);
  }
  for (int round = 0; round < 2; ++round) {
    if (free[kDeltaT]) {
      out.stages.push_back(Minimise(eval, kind, {kDeltaT}, x, bounds, "dt", out.warnings));
    }
    if (free[kDeltaTheta]) {
      out.stages.push_back(
          Minimise(eval, Kind::kMeanVertical, {kDeltaTheta}, x, bounds, "dtheta", out.warnings));
    }
    if (!horizontal.empty()) {
      std::string name;
      for (int k : horizontal) name += std::string(name.empty() ? "" : ", ") + ParameterName(k);
      out.stages.push_back(Minimise(eval, kind, horizontal, x, bounds, name, out.warnings));
    }
  }
}

}  // namespace probecal::bias::detail
