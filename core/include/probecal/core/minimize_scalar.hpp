// The minimum of a function of one variable on an interval, for the clock fits' inner searches
// (an offset at a fixed lag, a lag at its best offset, a drift): golden section, which only
// assumes one minimum in the bracket, and Brent's method, which adds parabolic steps through the
// last three points and so needs a third to a half of golden section's evaluations on the smooth,
// near-quadratic residual sums of squares these searches see, falling back to a golden step
// wherever the parabola is not trusted. Both stop when the bracket is `tolerance` wide; a
// function value of +inf (a trial the model refuses) is only ever taken as worse.
#pragma once

#include <cmath>
#include <limits>

namespace probecal::numeric {

// Golden-section search: the midpoint of the final bracket [a, b], b - a <= tolerance.
template <class F>
double GoldenSectionMinimum(F&& f, double a, double b, double tolerance) {
  constexpr double kG = 0.6180339887498949;
  double x1 = b - kG * (b - a), x2 = a + kG * (b - a);
  double f1 = f(x1), f2 = f(x2);
  while (b - a > tolerance) {
    if (f1 < f2) {
      b = x2, x2 = x1, f2 = f1;
      x1 = b - kG * (b - a), f1 = f(x1);
    } else {
      a = x1, x1 = x2, f1 = f2;
      x2 = a + kG * (b - a), f2 = f(x2);
    }
  }
  return 0.5 * (a + b);
}

// Brent's method (Brent 1973, "Algorithms for minimization without derivatives", ch. 5): the best
// point found, within tolerance / 2 of the minimum of a unimodal f on [a, b]. At most
// max_evaluations calls of f.
template <class F>
double BrentMinimum(F&& f, double a, double b, double tolerance, int max_evaluations = 200) {
  constexpr double kC = 0.3819660112501051;  // 2 - golden ratio
  constexpr double kEps = 4.0 * std::numeric_limits<double>::epsilon();
  double x = a + kC * (b - a), w = x, v = x;
  double fx = f(x), fw = fx, fv = fx;
  double d = 0.0, e = 0.0;  // the last step and the one before it
  for (int evaluations = 1; evaluations < max_evaluations; ++evaluations) {
    const double m = 0.5 * (a + b);
    const double tol1 = kEps * std::abs(x) + 0.25 * tolerance, tol2 = 2.0 * tol1;
    if (std::abs(x - m) <= tol2 - 0.5 * (b - a)) break;
    bool golden = true;
    if (std::abs(e) > tol1) {
      // The parabola through (v, fv), (w, fw), (x, fx): its vertex at x + p / q.
      const double r = (x - w) * (fx - fv);
      double q = (x - v) * (fx - fw);
      double p = (x - v) * q - (x - w) * r;
      q = 2.0 * (q - r);
      if (q > 0.0) p = -p;
      q = std::abs(q);
      const double before = e;
      e = d;
      // Taken only inside the bracket and when it moves less than half the step before last.
      if (std::abs(p) < std::abs(0.5 * q * before) && p > q * (a - x) && p < q * (b - x)) {
        d = p / q;
        const double u = x + d;
        if (u - a < tol2 || b - u < tol2) d = m >= x ? tol1 : -tol1;
        golden = false;
      }
    }
    if (golden) {
      e = x >= m ? a - x : b - x;
      d = kC * e;
    }
    const double u = std::abs(d) >= tol1 ? x + d : x + (d > 0.0 ? tol1 : -tol1);
    const double fu = f(u);
    if (fu <= fx) {
      (u >= x ? a : b) = x;
      v = w, fv = fw;
      w = x, fw = fx;
      x = u, fx = fu;
    } else {
      (u < x ? a : b) = u;
      if (fu <= fw || w == x) {
        v = w, fv = fw;
        w = u, fw = fu;
      } else if (fu <= fv || v == x || v == w) {
        v = u, fv = fu;
      }
    }
  }
  return x;
}

}  // namespace probecal::numeric
