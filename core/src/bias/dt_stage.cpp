// The dt stage (bias_internal.hpp, RefineDeltaT): scans of dt through several filters at once,
// the test that a filter's minimum is real, its error, and the bias-aware choice among filters.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "bias_internal.hpp"

namespace probecal::bias::detail {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// The dt scans also find each filter's minimum on this many consecutive parts of the segment.
constexpr std::size_t kBlocks = 5;
// How far (in the scan's point-to-point scatter) a filter's minimum must lie below the median
// of its scan: white noise alone leaves the lowest of 200 points about 3 below.
constexpr double kMinimumStandsOut = 8.0;
// The filter that locates the fast filters' minimum (Hz).
constexpr double kLocateHz = 1.0;

}  // namespace

namespace {

// A filter's answer for dt: its scan minimum refined by a parabola, and the standard error the
// curvature there and the residual's effective sample size predict.
struct Candidate {
  double cutoff = 0.0, dt = kNaN, sigma = kNaN;
};

// dt from lo to hi in steps of about h (at least 4), endpoints included.
std::vector<double> Grid(double lo, double hi, double h) {
  const int steps = std::max(4, static_cast<int>(std::ceil((hi - lo) / h - 1e-9)));
  std::vector<double> grid(static_cast<std::size_t>(steps + 1));
  for (std::size_t i = 0; i < grid.size(); ++i) {
    grid[i] = lo + (hi - lo) * static_cast<double>(i) / steps;
  }
  return grid;
}

// Scans dt over `grid` on `problem` through every filter of `cutoffs`; appends the candidates of
// the filters whose scan has an interior minimum (that stands out of its noise: `check_depth`,
// for scans over the whole range; and found again on most parts of the segment: `check_parts`).
void ScanFilters(Evaluator& eval, const BiasProblem& problem, std::span<const double> cutoffs,
                 const std::vector<double>& grid, Vector5 y, bool check_depth, bool check_parts,
                 std::vector<Candidate>& found) {
  const std::size_t nf = cutoffs.size();
  if (nf == 0) return;
  // Per grid point and filter: the variance over the segment, then over each of kBlocks parts.
  const std::size_t nb = kBlocks + 1, nc = nf * nb;
  std::vector<double> all(grid.size() * nc, kNaN);
  for (std::size_t i = 0; i < grid.size(); ++i) {
    y[kDeltaT] = grid[i];
    eval.FilteredVariances(problem, y, cutoffs, kBlocks, &all[i * nc]);
  }
  const double h = grid[1] - grid[0];
  // The refined minimum of column `col` (NaN without an interior minimum of positive curvature).
  const auto minimum = [&](std::size_t col, std::size_t& k, double& vmin, double& curvature) {
    k = 0;
    vmin = std::numeric_limits<double>::infinity();
    for (std::size_t i = 1; i + 1 < grid.size(); ++i) {
      const double v = all[i * nc + col];
      if (std::isfinite(v) && v < vmin) {
        vmin = v;
        k = i;
      }
    }
    if (k == 0) return kNaN;
    const double vl = all[(k - 1) * nc + col], vr = all[(k + 1) * nc + col];
    curvature = (vl + vr - 2.0 * vmin) / (h * h);
    if (!(curvature > 0.0)) return kNaN;
    return grid[k] + 0.5 * h * (vl - vr) / (vl + vr - 2.0 * vmin);
  };
  const double rate = problem.rate_hz();
  SegmentWind at;
  std::vector<double> fe, fn, column, wiggle;
  for (std::size_t c = 0; c < nf; ++c) {
    std::size_t k = 0;
    double vmin = 0.0, curvature = 0.0;
    const double dt = minimum(c * nb, k, vmin, curvature);
    if (!std::isfinite(dt)) continue;
    // The same filter on each part: the spread of their answers is an honest error where the
    // residual is not white (a filter that passes little of the aircraft's motion).
    double sum = 0.0, sum2 = 0.0;
    std::size_t parts = 0;
    for (std::size_t b = 1; b < nb; ++b) {
      std::size_t kb = 0;
      double vb = 0.0, cb = 0.0;
      const double d = minimum(c * nb + b, kb, vb, cb);
      if (!std::isfinite(d)) continue;
      sum += d;
      sum2 += d * d;
      ++parts;
    }
    // More than one part without a minimum: undetermined.
    if (check_parts && parts + 1 < kBlocks) continue;
    double spread = 0.0;
    if (parts > 1) {
      const double mean = sum / static_cast<double>(parts);
      spread =
          std::sqrt(std::max(0.0, (sum2 - parts * mean * mean) / static_cast<double>(parts - 1)) /
                    static_cast<double>(parts));
    }
    y[kDeltaT] = grid[k];
    eval.Count();
    if (!problem.Evaluate(FromArray(y), at)) continue;
    FilterForDeltaT(at.east, rate, cutoffs[c], fe);
    FilterForDeltaT(at.north, rate, cutoffs[c], fn);
    const std::size_t edge = FilterEdge(rate, cutoffs[c]);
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
    // median by far more than the scan wiggles from point to point (second differences, which
    // a smooth basin does not have; a fast filter's narrow minimum sits on such a plateau).
    if (check_depth) {
      column.clear();
      wiggle.clear();
      for (std::size_t i = 0; i < grid.size(); ++i) {
        const double v = all[i * nc + c * nb];
        if (!std::isfinite(v)) continue;
        column.push_back(v);
        if (i >= 2 && std::isfinite(all[(i - 1) * nc + c * nb] + all[(i - 2) * nc + c * nb])) {
          wiggle.push_back(
              std::abs(v - 2.0 * all[(i - 1) * nc + c * nb] + all[(i - 2) * nc + c * nb]));
        }
      }
      if (wiggle.size() < 4) continue;
      std::nth_element(column.begin(), column.begin() + column.size() / 2, column.end());
      std::nth_element(wiggle.begin(), wiggle.begin() + wiggle.size() / 2, wiggle.end());
      const double scatter = wiggle[wiggle.size() / 2] / (0.6745 * std::sqrt(6.0));
      if (!(column[column.size() / 2] - vmin >= kMinimumStandsOut * scatter)) continue;
    }
    // O(dt) = <(r + j d)^2>: curvature = 2 <j^2>; least squares: var(d) = 2 O / (N_eff curv).
    Candidate cand;
    cand.cutoff = cutoffs[c];
    cand.dt = dt;
    cand.sigma = std::max(std::sqrt(2.0 * vmin / (effective * curvature)), spread);
    found.push_back(cand);
  }
}

}  // namespace

StageReport RefineDeltaT(Evaluator& eval, Vector5& x, const Bounds& bounds, double step_s,
                         bool whole_range, std::vector<std::string>& warnings) {
  const BiasCorrectionOptions& o = eval.options();
  std::vector<double> slow, fast;
  for (double c : {0.0, 0.02, 0.1, 0.3, 1.0, 3.0}) {
    if (c < o.highpass_hz) (&eval.ProblemFor(c) == &eval.coarse() ? slow : fast).push_back(c);
  }
  (&eval.ProblemFor(o.highpass_hz) == &eval.coarse() ? slow : fast).push_back(o.highpass_hz);
  // Near the last answer: only the filters the last whole-range scan found a minimum with.
  const auto& accepted = eval.dt_filters();
  if (!whole_range && !accepted.empty()) {
    const auto keep = [&](std::vector<double>& v) {
      std::erase_if(v, [&](double c) { return std::ranges::find(accepted, c) == accepted.end(); });
    };
    keep(slow);
    keep(fast);
  } else {
    whole_range = true;
  }
  StageReport report;
  report.name = "dt";
  const int start = eval.evaluations();
  const double lo = bounds.lower[kDeltaT], hi = bounds.upper[kDeltaT];
  const double h = step_s;
  const auto around = [&](double centre, double half) {
    return Grid(std::max(lo, centre - half), std::min(hi, centre + half), half < 0.5 ? 0.5 * h : h);
  };
  std::vector<Candidate> found;
  // The slow filters see the whole segment (strided): the whole range, or around x.
  ScanFilters(eval, eval.coarse(), slow, whole_range ? Grid(lo, hi, h) : around(x[kDeltaT], 0.5), x,
              whole_range, true, found);
  // The fast filters have a minimum narrower than the scan step on a plateau, anywhere in the
  // range (motion the airframe shares with the gusts moves the slow filters' dt by up to a few
  // seconds). It is located by a filter at about 1 Hz (fast enough to be near the fast
  // filters' answer, its minimum wide enough for the step): the slow scan's, or, once, a scan of
  // the fine window over the whole range; then every fast filter is scanned near it at half the
  // step.
  if (!fast.empty()) {
    double centre = x[kDeltaT];
    if (whole_range) {
      centre = kNaN;
      for (const Candidate& c : found) {
        if (c.cutoff >= kLocateHz) centre = c.dt;
      }
      if (!std::isfinite(centre)) {
        if (!eval.fast_scanned()) {
          std::vector<double> locators;
          for (double c : fast) {
            if (c <= kLocateHz) locators.push_back(c);
          }
          // Without a locator the fast filters are not used: their narrow minimum alone is
          // easily mimicked by noise on the plateau.
          std::vector<Candidate> located;
          if (!locators.empty()) {
            ScanFilters(eval, eval.fine(), locators, Grid(lo, hi, h), x, true, true, located);
          }
          eval.set_fast_dt(located.empty() ? kNaN : located.back().dt);
        }
        centre = eval.fast_dt();
      }
    }
    if (std::isfinite(centre)) {
      ScanFilters(eval, eval.fine(), fast, around(centre, 0.25), x, false, true, found);
    }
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
  if (whole_range) {
    std::vector<double> cutoffs, dts;
    for (const Candidate& c : found) {
      cutoffs.push_back(c.cutoff);
      dts.push_back(std::clamp(c.dt, lo, hi));
    }
    eval.set_dt_filters(std::move(cutoffs));
    eval.set_dt_candidates(std::move(dts));
  }
  eval.set_dt_systematic(systematic);
  eval.set_dt_scan_sigma(best_sigma);
  eval.set_dt_cutoff(best_cutoff);
  x[kDeltaT] = best_dt;
  Bounds local = bounds;
  local.lower[kDeltaT] = std::max(lo, best_dt - h);
  local.upper[kDeltaT] = std::min(hi, best_dt + h);
  std::vector<std::string> ignored;  // the local bounds are not the user's
  report.before = eval(Kind::kHighPass, x);
  const StageReport refined =
      Minimise(eval, Kind::kHighPass, {kDeltaT}, x, local, "dt", ignored, 0.5);
  report.after = refined.after;
  const double margin = 1e-3 * (hi - lo);
  if (x[kDeltaT] <= lo + margin || x[kDeltaT] >= hi - margin) {
    warnings.push_back("dt: the best dt is at the bound (" + std::to_string(x[kDeltaT]) +
                       " s); widen max_abs_dt_s");
  }
  if (found.empty()) {
    warnings.emplace_back("dt: no filter's scan had a clear minimum; dt kept from the last stage");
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
