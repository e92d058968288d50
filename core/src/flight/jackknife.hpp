// The clock ties' jackknife (their slow-error uncertainty): each of G groups of samples left out
// in turn, the clock refitted from the whole record's answer (by NewtonRefit in the INS and
// wind-triangle ties), and the standard error sqrt((G - 1) / G * sum (x - mean)^2) of the G
// answers.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <span>
#include <utility>

namespace probecal::flight::detail {

inline double JackknifeStandardError(std::span<const double> x) {
  if (x.size() < 2) return 0.0;
  double mean = 0.0, ss = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  for (double v : x) ss += (v - mean) * (v - mean);
  const auto g = static_cast<double>(x.size());
  return std::sqrt(ss * (g - 1.0) / g);
}

// Two Newton steps on cost(offset, drift_ppm) from (offset, drift_ppm), the drift held where it
// is not free; central differences of h0 s and h1 ppm (eight evaluations a step, where a simplex
// took about a hundred: near its minimum the cost is quadratic). Each step stays within `reach` s
// and 300 ppm of the start and must lower the cost; a cost that is not convex there stops them.
template <class Cost>
std::pair<double, double> NewtonRefit(Cost&& cost, double offset, double drift_ppm, bool drift_free,
                                      double reach, double h0 = 1e-3, double h1 = 2.0) {
  double o = offset, d = drift_ppm;
  for (int step = 0; step < 2; ++step) {
    const double c = cost(o, d);
    const double cp0 = cost(o + h0, d), cm0 = cost(o - h0, d);
    const double g0 = (cp0 - cm0) / (2.0 * h0), h00 = (cp0 - 2.0 * c + cm0) / (h0 * h0);
    if (!std::isfinite(g0) || !(h00 > 0.0) || !std::isfinite(h00)) break;
    Eigen::Vector2d delta(-g0 / h00, 0.0);
    if (drift_free) {
      const double cp1 = cost(o, d + h1), cm1 = cost(o, d - h1);
      const double cpp = cost(o + h0, d + h1), cmm = cost(o - h0, d - h1);
      Eigen::Matrix2d h;
      h(0, 0) = h00;
      h(1, 1) = (cp1 - 2.0 * c + cm1) / (h1 * h1);
      h(0, 1) = h(1, 0) = (cpp - cp0 - cp1 + 2.0 * c - cm0 - cm1 + cmm) / (2.0 * h0 * h1);
      const Eigen::Vector2d g(g0, (cp1 - cm1) / (2.0 * h1));
      if (!h.allFinite() || !g.allFinite() || !(h.determinant() > 0.0)) break;
      delta = -h.ldlt().solve(g);
    }
    if (!delta.allFinite()) break;
    // Backtracking: a step that does not lower the cost is halved (a cost only roughly quadratic,
    // gusts in a wind-triangle tie), at most four times.
    bool lowered = false;
    for (int half = 0; half < 5 && !lowered; ++half, delta *= 0.5) {
      const double no = std::clamp(o + delta(0), offset - reach, offset + reach);
      const double nd = std::clamp(d + delta(1), drift_ppm - 300.0, drift_ppm + 300.0);
      if (cost(no, nd) < c) {
        o = no;
        d = nd;
        lowered = true;
      }
    }
    if (!lowered) break;
  }
  return {o, d};
}

}  // namespace probecal::flight::detail
