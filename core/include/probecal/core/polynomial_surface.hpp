// Bivariate polynomial surfaces z(x, y) of total degree N (all x^i y^j with i + j <= N), written in
// a tensor Legendre basis P_i(x') P_j(y') over inputs scaled to [-1, 1]. The span is exactly that
// of the monomials, but the basis is close to orthogonal on the calibration domain, so the design
// matrix stays well conditioned up to order 8 and the coefficients do not cancel each other.
//
// Term order: by total degree d = 0..N, and within one degree by the power of y, j = 0..d
// (x-power i = d - j). The first TermCount(k) terms are therefore the order-k basis, which lets
// one QR factorisation serve every lower order (see surface_fit.hpp).
#pragma once

#include <array>
#include <span>
#include <vector>

#include "probecal/core/error.hpp"

namespace probecal {

inline constexpr int kMaxSurfaceOrder = 8;

constexpr int TermCount(int order) { return (order + 1) * (order + 2) / 2; }

// Affine map of each input to [-1, 1]: x' = (x - centre) / half_range.
struct InputScaling {
  std::array<double, 2> centre = {0.0, 0.0};
  std::array<double, 2> half_range = {1.0, 1.0};

  // Centre and half range of the data's bounding box (half range never below 1e-12).
  static InputScaling FromData(std::span<const double> x, std::span<const double> y);

  [[nodiscard]] double ScaleX(double x) const { return (x - centre[0]) / half_range[0]; }
  [[nodiscard]] double ScaleY(double y) const { return (y - centre[1]) / half_range[1]; }
};

// P_0(s) .. P_order(s) into out[0..order].
inline void LegendreValues(int order, double s, double* out) {
  out[0] = 1.0;
  if (order >= 1) out[1] = s;
  for (int n = 1; n < order; ++n) {
    const double dn = n;
    out[n + 1] = ((2.0 * dn + 1.0) * s * out[n] - dn * out[n - 1]) / (dn + 1.0);
  }
}

// All TermCount(order) basis values at scaled inputs (xs, ys).
inline void SurfaceBasis(int order, double xs, double ys, double* out) {
  double lx[kMaxSurfaceOrder + 1];
  double ly[kMaxSurfaceOrder + 1];
  LegendreValues(order, xs, lx);
  LegendreValues(order, ys, ly);
  int k = 0;
  for (int d = 0; d <= order; ++d) {
    for (int j = 0; j <= d; ++j) out[k++] = lx[d - j] * ly[j];
  }
}

struct PolynomialSurface {
  int order = 0;
  InputScaling scaling;
  std::vector<double> coefficients;  // TermCount(order) values, in the term order above

  [[nodiscard]] double Evaluate(double x, double y) const;
  [[nodiscard]] Status Validate() const;
};

}  // namespace probecal
