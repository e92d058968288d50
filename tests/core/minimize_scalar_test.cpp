// The one-dimensional minimisers of the clock fits (minimize_scalar.hpp): both find the minimum
// of smooth, kinked, flat-bottomed and edge-minimum functions to their tolerance, treat +inf as
// worse, and Brent's method needs far fewer evaluations than golden section on the near-quadratic
// residual sums of squares the clock fits see.
#include "probecal/core/minimize_scalar.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>

namespace probecal::numeric {
namespace {

struct Case {
  const char* name;
  std::function<double(double)> f;
  double a, b, minimum;
};

TEST(MinimizeScalar, BothFindTheMinimumToTheTolerance) {
  const double inf = std::numeric_limits<double>::infinity();
  const Case cases[] = {
      {"quadratic", [](double x) { return (x - 0.3) * (x - 0.3); }, -1.0, 2.0, 0.3},
      {"kink", [](double x) { return std::abs(x + 0.7); }, -2.0, 1.0, -0.7},
      {"quartic", [](double x) { return std::pow(x - 1.1, 4.0); }, 0.0, 3.0, 1.1},
      {"cosine", [](double x) { return -std::cos(x - 0.2); }, -1.0, 1.5, 0.2},
      {"edge", [](double x) { return x; }, 0.0, 1.0, 0.0},
      {"refused", [inf](double x) { return x < 0.1 ? inf : (x - 0.4) * (x - 0.4); }, 0.0, 1.0, 0.4},
      {"offset of 82.5 s", [](double x) { return 1e6 * (x - 82.49876) * (x - 82.49876) + 3.0; },
       82.45, 82.55, 82.49876},
  };
  for (const Case& c : cases) {
    for (const double tol : {1e-3, 1e-5, 1e-7}) {
      const double golden = GoldenSectionMinimum(c.f, c.a, c.b, tol);
      const double brent = BrentMinimum(c.f, c.a, c.b, tol);
      EXPECT_NEAR(golden, c.minimum, tol) << c.name << " " << tol;
      EXPECT_NEAR(brent, c.minimum, tol) << c.name << " " << tol;
    }
  }
}

TEST(MinimizeScalar, BrentNeedsFewerEvaluationsOnNoisyQuadratics) {
  // A residual sum of squares near its minimum: a parabola plus a little roughness.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> where(-0.03, 0.03);
  int golden_calls = 0, brent_calls = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const double x0 = where(rng);
    const auto f = [x0](double x) {
      return 1.0 + 40.0 * (x - x0) * (x - x0) + 1e-9 * std::sin(9e3 * x);
    };
    const double g = GoldenSectionMinimum(
        [&](double x) {
          ++golden_calls;
          return f(x);
        },
        -0.04, 0.04, 1e-5);
    const double b = BrentMinimum(
        [&](double x) {
          ++brent_calls;
          return f(x);
        },
        -0.04, 0.04, 1e-5);
    EXPECT_NEAR(g, x0, 1e-5);
    EXPECT_NEAR(b, x0, 1e-5);
  }
  EXPECT_LT(brent_calls, golden_calls / 2) << brent_calls << " vs " << golden_calls;
}

TEST(MinimizeScalar, BrentStopsAtItsEvaluationLimit) {
  int calls = 0;
  BrentMinimum(
      [&](double x) {
        ++calls;
        return std::abs(x);
      },
      -1.0, 2.0, 1e-15, 25);
  EXPECT_LE(calls, 25);
}

}  // namespace
}  // namespace probecal::numeric
