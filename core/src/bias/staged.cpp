// The evaluator, NLopt's bounded Nelder-Mead and the dt scan (bias_internal.hpp).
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
constexpr Vector5 kTolerance = {1e-4, 1e-4, 1e-4, 1e-6, 1e-5};

struct Trampoline {
  Evaluator* eval;
  Kind kind;
  const std::vector<int>* free;
  Vector5 x;
  std::size_t limit;
};

double Objective(unsigned n, const double* y, double* /*grad*/, void* data) {
  auto* t = static_cast<Trampoline*>(data);
  for (unsigned i = 0; i < n; ++i) t->x[static_cast<std::size_t>((*t->free)[i])] = y[i];
  const double v = (*t->eval)(t->kind, t->x, t->limit);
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
    : problem_(problem),
      options_(options),
      conditioning_(ChooseConditioning(problem.aircraft_east(), problem.aircraft_north())),
      dt_cutoff_hz_(options.highpass_hz) {}

double Evaluator::operator()(Kind kind, const Vector5& x, std::size_t limit) {
  ++evaluations_;
  if (!problem_.Evaluate(FromArray(x), wind_, false, limit)) return kNaN;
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
      return HighPassVariance(wind_, problem_.rate_hz(), dt_cutoff_hz_, scratch_);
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
                     std::vector<std::string>& warnings, std::size_t limit) {
  StageReport report;
  report.name = name;
  report.objective = Describe(kind);
  const int start = eval.evaluations();
  report.before = eval(kind, x, limit);
  const auto n = static_cast<unsigned>(free.size());
  nlopt::opt opt(nlopt::LN_NELDERMEAD, n);
  std::vector<double> lo(n), hi(n), y(n), step(n), tol(n);
  for (unsigned i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(free[i]);
    lo[i] = bounds.lower[k];
    hi[i] = bounds.upper[k];
    y[i] = std::clamp(x[k], lo[i], hi[i]);
    step[i] = std::min(kStep[k], 0.25 * (hi[i] - lo[i]));
    tol[i] = kTolerance[k];
  }
  Trampoline t{&eval, kind, &free, x, limit};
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
  report.after = eval(kind, x, limit);
  report.evaluations = eval.evaluations() - start;
  return report;
}

bool Evaluator::FilteredVariances(const Vector5& x, std::span<const double> cutoffs, double* out,
                                  std::size_t limit) {
  ++evaluations_;
  if (!problem_.Evaluate(FromArray(x), wind_, false, limit)) return false;
  for (std::size_t i = 0; i < cutoffs.size(); ++i) {
    out[i] = HighPassVariance(wind_, problem_.rate_hz(), cutoffs[i], scratch_);
  }
  return true;
}

StageReport RefineDeltaT(Evaluator& eval, Vector5& x, const Bounds& bounds, double step_s,
                         std::vector<std::string>& warnings) {
  const BiasCorrectionOptions& o = eval.options();
  std::vector<double> cutoffs;
  for (double c : {0.0, 0.02, 0.1, 0.3, 1.0, 3.0}) {
    if (c < o.highpass_hz) cutoffs.push_back(c);
  }
  cutoffs.push_back(o.highpass_hz);
  const std::size_t nc = cutoffs.size();
  StageReport report;
  report.name = "dt";
  const int start = eval.evaluations();
  const double lo = bounds.lower[kDeltaT], hi = bounds.upper[kDeltaT];
  const int steps = std::max(4, static_cast<int>(std::ceil((hi - lo) / step_s)));
  const double h = (hi - lo) / steps;
  std::vector<double> grid(static_cast<std::size_t>(steps + 1));
  std::vector<double> values(grid.size() * nc, kNaN);
  Vector5 y = x;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    grid[i] = lo + h * static_cast<double>(i);
    y[kDeltaT] = grid[i];
    eval.FilteredVariances(y, cutoffs, &values[i * nc]);
  }
  // Per filter: its grid minimum (refined by a parabola), the curvature there and the
  // residual's correlation give a predicted standard error.
  struct Candidate {
    double cutoff = 0.0, dt = kNaN, sigma = kNaN;
  };
  std::vector<Candidate> found;
  SegmentWind at;
  std::vector<double> fe, fn;
  for (std::size_t c = 0; c < nc; ++c) {
    std::size_t k = 0;
    double vmin = std::numeric_limits<double>::infinity();
    for (std::size_t i = 1; i + 1 < grid.size(); ++i) {
      const double v = values[i * nc + c];
      if (std::isfinite(v) && v < vmin) {
        vmin = v;
        k = i;
      }
    }
    if (k == 0) continue;
    const double vl = values[(k - 1) * nc + c], vr = values[(k + 1) * nc + c];
    const double curvature = (vl + vr - 2.0 * vmin) / (h * h);
    if (!(curvature > 0.0)) continue;
    y[kDeltaT] = grid[k];
    eval.Count();
    if (!eval.problem().Evaluate(FromArray(y), at)) continue;
    FilterForDeltaT(at.east, eval.problem().rate_hz(), cutoffs[c], fe);
    FilterForDeltaT(at.north, eval.problem().rate_hz(), cutoffs[c], fn);
    const std::size_t edge = FilterEdge(eval.problem().rate_hz(), cutoffs[c]);
    double r2 = 0.0, lag = 0.0;
    std::size_t n = 0;
    for (std::size_t i = edge + 1; i + edge < at.size(); ++i) {
      if (!std::isfinite(fe[i] + fn[i] + fe[i - 1] + fn[i - 1])) continue;
      r2 += fe[i] * fe[i] + fn[i] * fn[i];
      lag += fe[i] * fe[i - 1] + fn[i] * fn[i - 1];
      ++n;
    }
    if (n < 100 || !(r2 > 0.0)) continue;
    const double rho = std::clamp(lag / r2, 0.0, 0.9999);
    const double effective = static_cast<double>(n) * (1.0 - rho) / (1.0 + rho);
    // A filter that passes only noise (nothing of the aircraft's motion at its frequencies) has
    // a flat scan whose lowest point is anywhere: its minimum must stand out of the scan's
    // median by far more than a variance estimate of N_eff samples scatters.
    std::vector<double> column;
    for (std::size_t i = 0; i < grid.size(); ++i) {
      if (std::isfinite(values[i * nc + c])) column.push_back(values[i * nc + c]);
    }
    std::nth_element(column.begin(), column.begin() + column.size() / 2, column.end());
    const double depth = (column[column.size() / 2] - vmin) / vmin;
    if (!(depth >= 10.0 * std::sqrt(2.0 / effective))) continue;
    // O(dt) = <(r + j d)^2>: curvature = 2 <j^2>; least squares: var(d) = 2 O / (N_eff curv).
    Candidate cand;
    cand.cutoff = cutoffs[c];
    cand.dt = grid[k] + 0.5 * h * (vl - vr) / (vl + vr - 2.0 * vmin);
    cand.sigma = std::sqrt(2.0 * vmin / (effective * curvature));
    found.push_back(cand);
  }
  // Bias-aware choice: the highest cutoff is the least biased by motion the airframe shares
  // with the gusts; a lower one pays for its distance from it beyond twice the reference's own
  // error. The reference's systematic error is estimated from its lower neighbour, as a bias
  // falling with the square of the cutoff (an airframe lagging the gusts) would leave it.
  double best_sigma = kNaN, best_cutoff = o.highpass_hz, best_dt = x[kDeltaT], systematic = 0.0;
  if (!found.empty()) {
    const Candidate& top = found.back();
    double best_mse = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < found.size(); ++c) {
      const Candidate& f = found[c];
      double bias = 0.0;
      if (c + 1 < found.size()) {
        bias = std::max(0.0, std::abs(f.dt - top.dt) - 2.0 * top.sigma);
      } else if (c > 0 && found[c - 1].cutoff > 0.0) {
        const double ratio = f.cutoff / found[c - 1].cutoff;
        bias = std::abs(f.dt - found[c - 1].dt) / (ratio * ratio - 1.0);
      }
      const double mse = f.sigma * f.sigma + bias * bias;
      if (mse < best_mse) {
        best_mse = mse;
        best_sigma = f.sigma;
        best_cutoff = f.cutoff;
        best_dt = std::clamp(f.dt, lo, hi);
        systematic = bias;
      }
    }
  }
  eval.set_dt_systematic(systematic);
  eval.set_dt_cutoff(best_cutoff);
  x[kDeltaT] = best_dt;
  Bounds local = bounds;
  local.lower[kDeltaT] = std::max(lo, best_dt - h);
  local.upper[kDeltaT] = std::min(hi, best_dt + h);
  std::vector<std::string> ignored;  // the local bounds are not the user's
  report.before = eval(Kind::kHighPass, x);
  const StageReport refined = Minimise(eval, Kind::kHighPass, {kDeltaT}, x, local, "dt", ignored);
  report.after = refined.after;
  const double margin = 1e-3 * (hi - lo);
  if (x[kDeltaT] <= lo + margin || x[kDeltaT] >= hi - margin) {
    warnings.push_back("dt: the best dt is at the bound (" + std::to_string(x[kDeltaT]) +
                       " s); widen max_abs_dt_s");
  }
  char text[160];
  if (best_cutoff > 0.0) {
    std::snprintf(text, sizeof text,
                  "horizontal variance high-passed at %.2f Hz (predicted sigma %.1f ms, "
                  "systematic %.1f ms)",
                  best_cutoff, 1e3 * best_sigma, 1e3 * systematic);
  } else {
    std::snprintf(text, sizeof text,
                  "horizontal variance, Eq. 15 (predicted sigma %.1f ms, systematic %.1f ms)",
                  1e3 * best_sigma, 1e3 * systematic);
  }
  report.objective = text;
  report.evaluations = eval.evaluations() - start;
  return report;
}

}  // namespace probecal::bias::detail
