// A stream's clock from a reference that sees its signal through its own response
// (clock_estimation.hpp, FitReferenceResponse): the reference record i at t_i holds
//     y_i = bias + scale * mean over its window of (L_tau x)(s),  s on the stream clock,
// with L_tau a first-order lag and the window the record's averaging (ArduPilot's read-period
// mean), and t = s + offset + drift (s - centre). Offset, drift and tau minimise the residual with
// scale and bias fitted at every trial (variable projection). First a scan of the offset on a
// grid of tau (the lag and the offset trade against each other, so each tau has its own best
// offset), then nested one-dimensional searches of the three. The offset's uncertainty is the
// largest of: the covariance from the Jacobian of the residuals (inflated by their lag-one
// autocorrelation), the spread of the tau profile's offsets weighted by their likelihood (near tau
// = 0 a lag is a shift to first order), and a jackknife over sixteen blocks of records (slow
// errors).
#include <nlopt.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <vector>

#include "jackknife.hpp"
#include "probecal/core/flight/clock_estimation.hpp"
#include "reference_model.hpp"

namespace probecal::flight {
namespace {

using detail::LaggedSignal;
using detail::Params;
using detail::Problem;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

Status ReferenceResponseOptions::Validate() const {
  const auto bad = [](const char* what) {
    return MakeError(ErrorCode::kInvalidArgument, std::string("reference response: ") + what);
  };
  if (average == ReferenceAverage::kFixed && !(average_s > 0.0 && average_s <= 10.0)) {
    return bad("average_s in (0, 10] s");
  }
  if (!(max_time_constant_s >= 0.0 && max_time_constant_s <= 10.0)) {
    return bad("max_time_constant_s in [0, 10] s");
  }
  if (time_constant_s && !(*time_constant_s >= 0.0 && *time_constant_s <= 10.0)) {
    return bad("time_constant_s in [0, 10] s");
  }
  if (drift_ppm && !(std::abs(*drift_ppm) <= 1e4)) return bad("drift_ppm within +-10000");
  if (!(max_drift_ppm >= 0.0 && max_drift_ppm <= 1e4)) return bad("max_drift_ppm in [0, 10000]");
  if (!(std::abs(pitot_behind_probe_m) <= 5.0)) return bad("pitot_behind_probe_m within +-5 m");
  if (!(search_half_width_s > 0.0 && search_half_width_s <= 600.0)) {
    return bad("search_half_width_s in (0, 600] s");
  }
  return {};
}

Result<ReferenceResponseFit> FitReferenceResponse(
    double t0_s, double dt_s, std::span<const double> x, std::span<const double> ref_t,
    std::span<const double> ref_y, double initial_offset_s, const ReferenceResponseOptions& o) {
  if (auto ok = o.Validate(); !ok) return std::unexpected(ok.error());
  if (!(dt_s > 0.0) || ref_t.size() != ref_y.size() || !std::isfinite(initial_offset_s)) {
    return MakeError(ErrorCode::kInvalidArgument, "reference response: bad arguments");
  }
  LaggedSignal signal(t0_s, dt_s, x, o.pitot_behind_probe_m);
  if (!signal.Usable()) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "reference response: the signal is too short or mostly invalid");
  }
  // Each record's window (reference seconds).
  std::vector<double> intervals;
  for (std::size_t i = 1; i < ref_t.size(); ++i) {
    const double d = ref_t[i] - ref_t[i - 1];
    if (d > 0.0 && std::isfinite(d)) intervals.push_back(d);
  }
  double median_interval = 0.0;
  if (!intervals.empty()) {
    std::nth_element(intervals.begin(), intervals.begin() + intervals.size() / 2, intervals.end());
    median_interval = intervals[intervals.size() / 2];
  }
  const auto window_of = [&](std::size_t i) {
    switch (o.average) {
      case ReferenceAverage::kNone:
        return 0.0;
      case ReferenceAverage::kFixed:
        return o.average_s;
      case ReferenceAverage::kSincePreviousRecord: {
        const double d = i > 0 ? ref_t[i] - ref_t[i - 1] : kNaN;
        return d > 0.0 && d <= 1.5 * median_interval ? d : median_interval;
      }
    }
    return 0.0;
  };
  const double max_tau = o.time_constant_s ? *o.time_constant_s : o.max_time_constant_s;
  const double width = o.search_half_width_s;
  std::vector<double> t, y, window;
  double sum_s = 0.0;
  for (std::size_t i = 0; i < ref_t.size(); ++i) {
    if (!std::isfinite(ref_t[i]) || !std::isfinite(ref_y[i])) continue;
    const double w = window_of(i);
    const double s = ref_t[i] - initial_offset_s;
    const double early = s - width - w - std::min(5.0 * max_tau, 10.0) - 0.05;
    const double late = s + width + 0.05;
    if (early < signal.Start() || late > signal.End() || !signal.Clean(early, late)) continue;
    t.push_back(ref_t[i]);
    y.push_back(ref_y[i]);
    window.push_back(w);
    sum_s += s;
  }
  if (t.size() < 50) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "reference response: only " + std::to_string(t.size()) +
                         " reference records overlap the signal under the guessed offset");
  }
  const double centre = sum_s / static_cast<double>(t.size());
  Problem problem(signal, std::move(t), std::move(y), std::move(window), centre);

  // 1. The offset scanned for each tau of a grid (drift 0).
  std::vector<double> taus;
  if (o.time_constant_s) {
    taus.push_back(*o.time_constant_s);
  } else {
    for (double v :
         {0.0, 0.02, 0.05, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5, 0.7, 1.0, 1.4, 2.0, 3.0, 5.0}) {
      if (v <= o.max_time_constant_s + 1e-12) taus.push_back(v);
    }
  }
  const double step = std::clamp(width / 100.0, 0.002, 0.02);
  const double scan_step = std::clamp(width / 50.0, 0.002, 0.05);
  Params best{initial_offset_s, o.drift_ppm.value_or(0.0), taus.front()};
  double best_rss = std::numeric_limits<double>::infinity();
  std::vector<double> profile(taus.size(), std::numeric_limits<double>::infinity());
  std::vector<double> profile_offset(taus.size(), initial_offset_s);
  for (std::size_t k = 0; k < taus.size(); ++k) {
    Params p{initial_offset_s, o.drift_ppm.value_or(0.0), taus[k]};
    double scan_best = std::numeric_limits<double>::infinity(), at = initial_offset_s;
    // The scan only finds the basin: about 3000 records do (a 20-minute flight has 12 000), on
    // a grid of a fiftieth of the width (the basin of an airspeed record averaged over 0.1 s is
    // wider than 0.1 s), refined by Brent's method over the two grid steps around the best.
    problem.SetStride(problem.size() / 3000);
    for (double d = initial_offset_s - width; d <= initial_offset_s + width + 1e-12;
         d += scan_step) {
      p.offset = d;
      const double r = problem.Rss(p);
      if (r < scan_best) {
        scan_best = r;
        at = d;
      }
    }
    problem.SetStride(1);
    p.offset = numeric::BrentMinimum(
        [&](double d) {
          Params q = p;
          q.offset = d;
          return problem.Rss(q);
        },
        at - scan_step, at + scan_step, 1e-5);
    profile[k] = problem.Rss(p);
    profile_offset[k] = p.offset;
    if (profile[k] < best_rss) {
      best_rss = profile[k];
      best = p;
    }
  }
  if (!std::isfinite(best_rss)) {
    return MakeError(ErrorCode::kNumerical,
                     "reference response: the reference does not follow the signal (no positive "
                     "correlation near the guessed offset)");
  }
  // 2. Nested one-dimensional searches (Brent's method): the lag outside (each trial filters the
  // signal once), the offset inside (cheap: the filtered signal read at other times), the drift
  // in between.
  const bool tau_free = !o.time_constant_s && o.max_time_constant_s > 0.0;
  const bool drift_free = !o.drift_ppm && o.max_drift_ppm > 0.0;
  const double half = std::max(2.0 * step, 0.005);
  const auto best_offset = [&](Params& p) {
    const double centre_offset = p.offset;
    p.offset = numeric::BrentMinimum(
        [&](double d) {
          Params q = p;
          q.offset = d;
          return problem.Rss(q);
        },
        centre_offset - half, centre_offset + half, 1e-5);
    return problem.Rss(p);
  };
  const auto best_drift = [&](Params& p) {
    if (!drift_free) return;
    p.drift_ppm = numeric::BrentMinimum(
        [&](double d) {
          Params q = p;
          q.drift_ppm = d;
          return best_offset(q);
        },
        -o.max_drift_ppm, o.max_drift_ppm, 0.2);
    best_offset(p);
  };
  const auto profile_tau = [&](Params& p, double lo, double hi, double tolerance = 1e-4) {
    p.tau = numeric::BrentMinimum(
        [&](double tau) {
          Params q = p;
          q.tau = tau;
          return best_offset(q);
        },
        lo, hi, tolerance);
    best_offset(p);
  };
  for (int pass = 0; pass < 2; ++pass) {
    best_drift(best);
    if (tau_free) {
      std::size_t k = 0;
      for (std::size_t i = 0; i < taus.size(); ++i) {
        if (std::abs(taus[i] - best.tau) < std::abs(taus[k] - best.tau)) k = i;
      }
      const double lo = pass == 0 ? (k > 0 ? taus[k - 1] : 0.0) : std::max(0.0, best.tau - 0.02);
      const double hi = pass == 0 ? (k + 1 < taus.size() ? taus[k + 1] : o.max_time_constant_s)
                                  : std::min(o.max_time_constant_s, best.tau + 0.02);
      profile_tau(best, lo, hi);
    } else {
      best_offset(best);
    }
  }
  ReferenceResponseFit out;
  double scale = 1.0, bias = 0.0;
  const double rss = problem.Rss(best, &scale, &bias);
  const double syy = problem.Syy();
  const auto n = static_cast<double>(problem.size());
  // 3. Covariance of (offset, tau, drift, scale, bias) from the residuals' Jacobian.
  std::vector<double> w0, wp, wm;
  problem.Model(best, w0);
  std::vector<double> residual(problem.size());
  for (std::size_t i = 0; i < residual.size(); ++i) {
    residual[i] = problem.y()[i] - bias - scale * w0[i];
  }
  const int free_count = 1 + (tau_free ? 1 : 0) + (drift_free ? 1 : 0);
  Eigen::MatrixXd J(static_cast<Eigen::Index>(problem.size()), free_count + 2);
  const auto column = [&](int c, Params plus, Params minus, double h) {
    problem.Model(plus, wp);
    problem.Model(minus, wm);
    for (std::size_t i = 0; i < wp.size(); ++i) {
      J(static_cast<Eigen::Index>(i), c) = scale * (wp[i] - wm[i]) / h;
    }
  };
  {
    int c = 0;
    Params a = best, b = best;
    a.offset += 1e-3, b.offset -= 1e-3;
    column(c++, a, b, 2e-3);
    if (tau_free) {
      Params ta = best, tb = best;
      const double h = 5e-3;
      tb.tau = std::max(0.0, best.tau - h);
      ta.tau = tb.tau + 2.0 * h;
      column(c++, ta, tb, ta.tau - tb.tau);
    }
    if (drift_free) {
      Params da = best, db = best;
      da.drift_ppm += 1.0, db.drift_ppm -= 1.0;
      column(c++, da, db, 2.0);
    }
    for (std::size_t i = 0; i < w0.size(); ++i) {
      J(static_cast<Eigen::Index>(i), c) = w0[i];
      J(static_cast<Eigen::Index>(i), c + 1) = 1.0;
    }
  }
  double lag1 = 0.0, sum2 = 0.0;
  for (std::size_t i = 0; i < residual.size(); ++i) {
    sum2 += residual[i] * residual[i];
    if (i > 0) lag1 += residual[i] * residual[i - 1];
  }
  const double rho = sum2 > 0.0 ? std::clamp(lag1 / sum2, 0.0, 0.95) : 0.0;
  const double sigma2 = rss / std::max(1.0, n - (free_count + 2)) * (1.0 + rho) / (1.0 - rho);
  const Eigen::MatrixXd info = J.transpose() * J;
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(info);
  const Eigen::MatrixXd cov = sigma2 * cod.pseudoInverse();
  {
    int c = 0;
    out.clock.offset_sigma_s = std::sqrt(std::max(0.0, cov(c, c)));
    ++c;
    if (tau_free) {
      out.time_constant_sigma_s = std::sqrt(std::max(0.0, cov(c, c)));
      ++c;
    }
    if (drift_free) out.clock.drift_sigma_ppm = std::sqrt(std::max(0.0, cov(c, c)));
  }
  // Near tau = 0 a small lag is a shift to first order, so the local covariance understates the
  // offset's spread along the lag: the profile over the tau grid, weighted by its likelihood
  // (a flat prior on tau over the grid), gives its honest spread.
  double spread = 0.0;
  if (tau_free && taus.size() > 2) {
    double wsum = 0.0, m1 = 0.0, m2 = 0.0;
    for (std::size_t k = 0; k < taus.size(); ++k) {
      if (!std::isfinite(profile[k])) continue;
      const double lo = k > 0 ? taus[k - 1] : taus[k],
                   hi = k + 1 < taus.size() ? taus[k + 1] : taus[k];
      const double w =
          std::exp(-std::max(0.0, profile[k] - rss) / (2.0 * sigma2)) * 0.5 * (hi - lo);
      wsum += w;
      m1 += w * profile_offset[k];
      m2 += w * profile_offset[k] * profile_offset[k];
    }
    if (wsum > 0.0) {
      const double mean = m1 / wsum;
      spread = std::sqrt(std::max(0.0, m2 / wsum - mean * mean));
    }
  }
  // A jackknife over blocks of records: slow errors (a wandering reference, a misfit that
  // differs along the flight) show as the blocks' disagreement, which white-noise statistics
  // miss.
  double jackknife = 0.0;
  {
    constexpr std::size_t kBlocks = 16;
    std::vector<double> offsets;
    // (At most about 3000 records per refit: a long flight's blocks say the same with a part.)
    problem.SetStride(problem.size() / 3000);
    for (std::size_t k = 0; k < kBlocks; ++k) {
      problem.Exclude(k * problem.size() / kBlocks, (k + 1) * problem.size() / kBlocks);
      Params p = best;
      if (tau_free) {
        // (Each block's offset to well below the blocks' spread: tau to 1 ms.)
        profile_tau(p, std::max(0.0, best.tau - 0.1),
                    std::min(o.max_time_constant_s, best.tau + 0.1), 1e-3);
      } else {
        best_offset(p);
      }
      offsets.push_back(p.offset);
    }
    problem.Include();
    problem.SetStride(1);
    jackknife = detail::JackknifeStandardError(offsets);
  }
  out.clock.offset_sigma_s = std::max({out.clock.offset_sigma_s, spread, jackknife});
  if (!drift_free) out.clock.drift_sigma_ppm = 0.0;
  if (!tau_free) out.time_constant_sigma_s = 0.0;
  out.clock.offset_s = best.offset;
  out.clock.drift_ppm = best.drift_ppm;
  out.clock.centre_s = problem.centre();
  out.clock.samples = problem.size();
  out.time_constant_s = best.tau;
  out.time_constant_estimated = tau_free;
  out.time_constant_at_bound = tau_free && best.tau >= o.max_time_constant_s * (1.0 - 1e-3);
  out.average_s = o.average == ReferenceAverage::kNone    ? 0.0
                  : o.average == ReferenceAverage::kFixed ? o.average_s
                                                          : median_interval;
  out.correlation = syy > 0.0 ? std::sqrt(std::max(0.0, 1.0 - rss / syy)) : 0.0;
  out.residual_rms = std::sqrt(rss / n);
  out.scale = scale;
  out.bias = bias;
  out.evaluations = problem.evaluations;
  return out;
}

}  // namespace probecal::flight
