// The significance gate of the bias correction (bias_internal.hpp, GateParameters): a bias is
// applied only where the segment determines it. Per round, each free parameter's uncertainty is
// the joint least squares' (conditional on the parameters already held), at least the spread
// over disjoint parts and, for dt, its scan's own error and systematic part. A parameter is
// dropped (held at its null value) when, in this order of priority:
//   it is not determined: its sigma exceeds options.max_sigma, or it leans on a direction the
//     data do not see (dphi on an orbit acts almost exactly like dgamma * alpha), or (dt) the
//     whole segment's estimate lies more than 3 sigma from its disjoint parts' mean;
//   it sits at a bound (an optimiser that ran to a wall has found no minimum);
//   it is not significant: within options.min_significance sigma of its null value (what noise
//     alone gives: a likelihood-ratio test of one parameter);
//   it is negligible: it moves the wind by less than options.min_effect_mps.
// One parameter is dropped at a time (the least determined first), the others re-estimated
// without it, until every kept one passes.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Dense>

#include "bias_internal.hpp"
#include "probecal/core/text_format.hpp"

namespace probecal::bias::detail {
namespace {

constexpr Vector5 kNull = {0.0, 0.0, 0.0, 1.0, 0.0};
constexpr const char* kUnit[] = {"deg", "deg", "deg", "", "s"};
// A staged round that moves no parameter by more than this has converged (deg, deg, deg, 1, s):
// about twice the stages' stopping tolerances.
constexpr Vector5 kConverged = {2e-3, 2e-3, 2e-3, 2e-5, 2e-4};
constexpr double kPartsApart = 3.0;  // sigma between the whole segment's dt and its parts' mean

// The half range a parameter the data do not determine may take (its 1-sigma spread).
double HeldSpread(std::size_t h, const ParameterDecision& d, const Bounds& bounds,
                  const BiasCorrectionOptions& o) {
  static constexpr Vector5 kHalfRange = {10.0, 3.0, 10.0, 0.2, 5.0};
  if (std::isfinite(d.sigma) && d.sigma <= o.max_sigma[h]) {
    return std::max(d.sigma, std::abs(d.estimate - kNull[h]));
  }
  return 0.5 * std::min(kHalfRange[h], bounds.upper[h] - bounds.lower[h]);
}

// The covariance of the free parameters at x, with what the held ones may be: a kept estimate
// moves with a held value by -I_FF^-1 I_FH (dgamma takes up alpha * dphi on an orbit), over the
// held one's spread (its own sigma when it was merely insignificant, half its range when the data
// did not determine it).
CovarianceOfFree Marginal(Evaluator& eval, const Vector5& x, const Mask5& free,
                          const BiasCorrectionSummary& out, const Bounds& bounds) {
  const Matrix5 info = InformationAt(eval, x);
  CovarianceOfFree c = CovarianceFrom(info, free);
  std::vector<int> kept, held;
  for (int k = 0; k < kParameters; ++k)
    (free[static_cast<std::size_t>(k)] ? kept : held).push_back(k);
  if (kept.empty() || held.empty()) return c;
  const auto nf = static_cast<Eigen::Index>(kept.size());
  const auto nh = static_cast<Eigen::Index>(held.size());
  Eigen::MatrixXd iff(nf, nf), ifh(nf, nh);
  for (Eigen::Index a = 0; a < nf; ++a) {
    for (Eigen::Index b = 0; b < nf; ++b) iff(a, b) = info(kept[a], kept[b]);
    for (Eigen::Index b = 0; b < nh; ++b) ifh(a, b) = info(kept[a], held[b]);
  }
  const Eigen::MatrixXd d = -iff.completeOrthogonalDecomposition().solve(ifh);
  Eigen::VectorXd spread(nh);
  for (Eigen::Index b = 0; b < nh; ++b) {
    const auto h = static_cast<std::size_t>(held[b]);
    const double s = HeldSpread(h, out.decisions[h], bounds, eval.options());
    spread(b) = s * s;
  }
  const Eigen::MatrixXd added = d * spread.asDiagonal() * d.transpose();
  for (Eigen::Index a = 0; a < nf; ++a) {
    for (Eigen::Index b = 0; b < nf; ++b) c.covariance(kept[a], kept[b]) += added(a, b);
    const auto k = static_cast<std::size_t>(kept[a]);
    if (std::isfinite(c.sigma[k])) {
      c.sigma[k] = std::sqrt(std::max(0.0, c.covariance(kept[a], kept[a])));
    }
  }
  return c;
}

// Each free parameter's uncertainty at x given the free set, and its blind share.
Vector5 SigmaOf(Evaluator& eval, const Vector5& x, const Mask5& free,
                const std::optional<PartsEvidence>& parts, const BiasCorrectionSummary& out,
                const Bounds& bounds, Vector5* blind = nullptr) {
  const CovarianceOfFree c = Marginal(eval, x, free, out, bounds);
  if (blind != nullptr) *blind = c.blind;
  Vector5 s = c.sigma;
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (!free[k]) continue;
    if (parts && parts->spread[k] > s[k]) s[k] = parts->spread[k];
    if (k == kDeltaT) {
      if (eval.dt_scan_sigma() > s[k]) s[k] = eval.dt_scan_sigma();
      s[k] = std::hypot(s[k], eval.dt_systematic());
    }
    s[k] = std::hypot(s[k], eval.floor()[k]);
  }
  return s;
}

// The rms over the segment of |dW/dk| (m/s per unit of parameter k) at x.
Vector5 WindSensitivity(Evaluator& eval, const Vector5& x) {
  Vector5 out{};
  SegmentWind w;
  if (!eval.coarse().Evaluate(FromArray(x), w, true)) return out;
  for (int k = 0; k < kParameters; ++k) {
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < w.size(); ++i) {
      const double e = w.d_east[k][i], nn = w.d_north[k][i], u = w.d_up[k][i];
      const double v = e * e + nn * nn + u * u;
      if (!std::isfinite(v)) continue;
      sum += v;
      ++n;
    }
    out[static_cast<std::size_t>(k)] = n > 0 ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
  }
  return out;
}

// Why parameter i should be held, with its class (0 not determined, 1 at a bound, 2 not
// significant or negligible, 3 none) and a score ordering the worst first within a class.
struct Verdict {
  int cls = 3;
  double score = 0.0;
  std::string why;
};

Verdict Judge(std::size_t i, const Vector5& x, const Vector5& sigma, const Vector5& blind,
              const Vector5& sensitivity, const Bounds& bounds,
              const std::optional<PartsEvidence>& parts, const BiasCorrectionOptions& o) {
  Verdict v;
  // dt is the minimum of a scan over seconds, through a filter chosen per segment: where the
  // objective is flat (a laminar racetrack's few turns) the whole segment's minimum can lie far
  // from every part's (-0.25 s against parts at +2 ms, "4.4 sigma"). The parts' mean and the
  // whole estimate differ by less than their combined uncertainty when the data determine dt.
  const double apart = parts && i == kDeltaT ? std::abs(x[i] - parts->mean[i]) /
                                                   std::hypot(sigma[i], parts->spread[i])
                                             : 0.0;
  const double range = bounds.upper[i] - bounds.lower[i];
  const bool at_bound =
      x[i] <= bounds.lower[i] + 0.01 * range || x[i] >= bounds.upper[i] - 0.01 * range;
  const double z = std::abs(x[i] - kNull[i]) / sigma[i];
  const double effect = std::abs(x[i] - kNull[i]) * sensitivity[i];
  if (!(sigma[i] <= o.max_sigma[i])) {
    v.cls = 0;
    // The one leaning most on what the data do not see first, then the least determined.
    v.score = std::isfinite(sigma[i]) ? sigma[i] / o.max_sigma[i] : 1e30 * (1.0 + blind[i]);
    v.why = std::isfinite(sigma[i])
                ? FormatText("not determined by the segment (sigma %.3g %s, above %.3g)", sigma[i],
                             kUnit[i], o.max_sigma[i])
                : std::string(
                      "not determined by the segment (its geometry does not separate it "
                      "from the others)");
  } else if (apart > kPartsApart) {
    v.cls = 0;
    v.score = apart / kPartsApart;
    v.why = FormatText(
        "not determined by the segment (%.4g %s on the whole segment, %.4g on average over its %d "
        "disjoint parts: %.1f sigma apart)",
        x[i], kUnit[i], parts->mean[i], parts->count, apart);
  } else if (at_bound) {
    v.cls = 1;
    v.score = 1.0;
    v.why = FormatText("ran to its bound (%.4g %s)", x[i], kUnit[i]);
  } else if (!(z >= o.min_significance)) {
    v.cls = 2;
    v.score = -z;
    v.why = FormatText("not significant (%.4g %s is %.1f sigma from %g; %.1f needed)", x[i],
                       kUnit[i], z, kNull[i], o.min_significance);
  } else if (!(effect >= o.min_effect_mps)) {
    v.cls = 2;
    v.score = -o.min_significance - effect / o.min_effect_mps;  // after the insignificant
    v.why = FormatText("negligible (%.4g %s moves the wind by %.4f m/s rms; %.3f needed)", x[i],
                       kUnit[i], effect, o.min_effect_mps);
  }
  return v;
}

}  // namespace

Status HoldBlind(Evaluator& eval, Vector5& x, Mask5& free, BiasCorrectionSummary& out) {
  for (int round = 0; round < kParameters; ++round) {
    const CovarianceOfFree c = CovarianceFrom(InformationAt(eval, x), free);
    int worst = -1;
    for (int k = 0; k < kParameters; ++k) {
      const auto i = static_cast<std::size_t>(k);
      if (free[i] && c.blind[i] > 1e-6 &&
          (worst < 0 || c.blind[i] > c.blind[static_cast<std::size_t>(worst)])) {
        worst = k;
      }
    }
    if (worst < 0) return {};
    const auto w = static_cast<std::size_t>(worst);
    free[w] = false;
    x[w] = kNull[w];
    out.decisions[w].applied = false;
    out.decisions[w].reason =
        "not determined by the segment (its geometry does not separate it from the others)";
  }
  return {};
}

Status GateParameters(Evaluator& eval, Kind kind, Vector5 x, const Bounds& bounds,
                      const std::optional<PartsEvidence>& parts, BiasCorrectionSummary& out) {
  const BiasCorrectionOptions& o = eval.options();
  // The parameters a joint solve already held stay held.
  Mask5 free;
  for (int k = 0; k < kParameters; ++k) {
    free[static_cast<std::size_t>(k)] = out.decisions[static_cast<std::size_t>(k)].applied;
  }
  out.estimated = FromArray(x);
  const Vector5 first = SigmaOf(eval, x, free, parts, out, bounds);
  for (int k = 0; k < kParameters; ++k) {
    const auto i = static_cast<std::size_t>(k);
    ParameterDecision& d = out.decisions[i];
    d.estimate = x[i];
    d.sigma = free[i] ? first[i] : std::numeric_limits<double>::infinity();
    d.significance = std::abs(d.estimate - kNull[i]) / d.sigma;
  }
  for (int round = 0; o.gate && round < kParameters; ++round) {
    Vector5 blind{};
    const Vector5 sigma = SigmaOf(eval, x, free, parts, out, bounds, &blind);
    const Vector5 sensitivity = WindSensitivity(eval, x);
    // Each decision carries the estimate and uncertainty it was judged on (the last round's).
    for (int k = 0; k < kParameters; ++k) {
      const auto i = static_cast<std::size_t>(k);
      if (!free[i]) continue;
      ParameterDecision& d = out.decisions[i];
      d.estimate = x[i];
      d.sigma = sigma[i];
      d.significance = std::abs(d.estimate - kNull[i]) / d.sigma;
    }
    int worst = -1;
    Verdict worst_verdict;
    for (int k = 0; k < kParameters; ++k) {
      const auto i = static_cast<std::size_t>(k);
      if (!free[i]) continue;
      const Verdict v = Judge(i, x, sigma, blind, sensitivity, bounds, parts, o);
      if (v.cls < worst_verdict.cls ||
          (v.cls == worst_verdict.cls && v.cls < 3 && v.score > worst_verdict.score)) {
        worst = k;
        worst_verdict = v;
      }
    }
    if (worst < 0 || worst_verdict.cls == 3) break;
    const auto w = static_cast<std::size_t>(worst);
    free[w] = false;
    x[w] = kNull[w];
    out.decisions[w].applied = false;
    out.decisions[w].reason = worst_verdict.why;
    if (std::none_of(free.begin(), free.end(), [](bool f) { return f; })) break;
    // The kept ones again, without it.
    if (o.method == BiasMethod::kJoint) {
      if (auto ok = SolveJoint(eval, x, bounds, free, out); !ok) return ok;
    } else if (o.method == BiasMethod::kPaperLiteral) {
      PaperRounds(eval, kind, x, bounds, free, out);
    } else {
      // From the solution at hand: rounds until one moves no kept parameter by more than the
      // stages' own tolerance (another would not move it either).
      for (int r = 0; r < o.rounds; ++r) {
        const Vector5 before = x;
        StagedRound(eval, kind, x, bounds, free, 0.3, false, out);
        bool moved = false;
        for (std::size_t k = 0; k < x.size(); ++k) {
          moved = moved || (free[k] && std::abs(x[k] - before[k]) > kConverged[k]);
        }
        if (!moved) break;
      }
    }
  }
  out.parameters = FromArray(x);
  // The covariance of what is applied, with what the held ones may be (Uncertainty() adds the
  // spread and dt's own terms).
  const CovarianceOfFree c = Marginal(eval, x, free, out, bounds);
  for (int a = 0; a < kParameters; ++a) {
    for (int b = 0; b < kParameters; ++b) {
      out.covariance[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)] = c.covariance(a, b);
    }
  }
  out.sigma = c.sigma;
  return {};
}

}  // namespace probecal::bias::detail
