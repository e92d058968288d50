#include "probecal/core/polynomial_surface.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace probecal {

InputScaling InputScaling::FromData(std::span<const double> x, std::span<const double> y) {
  InputScaling s;
  const std::span<const double> inputs[2] = {x, y};
  for (int axis = 0; axis < 2; ++axis) {
    if (inputs[axis].empty()) continue;
    const auto [lo, hi] = std::ranges::minmax(inputs[axis]);
    s.centre[axis] = 0.5 * (lo + hi);
    s.half_range[axis] = std::max(0.5 * (hi - lo), 1e-12);
  }
  return s;
}

double PolynomialSurface::Evaluate(double x, double y) const {
  double basis[TermCount(kMaxSurfaceOrder)];
  SurfaceBasis(order, scaling.ScaleX(x), scaling.ScaleY(y), basis);
  double sum = 0.0;
  for (int k = 0; k < TermCount(order); ++k) sum += coefficients[k] * basis[k];
  return sum;
}

Status PolynomialSurface::Validate() const {
  if (order < 0 || order > kMaxSurfaceOrder) {
    return MakeError(ErrorCode::kInvalidArgument, "surface order " + std::to_string(order) +
                                                      " outside 0.." +
                                                      std::to_string(kMaxSurfaceOrder));
  }
  if (static_cast<int>(coefficients.size()) != TermCount(order)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "order-" + std::to_string(order) + " surface needs " +
                         std::to_string(TermCount(order)) + " coefficients, has " +
                         std::to_string(coefficients.size()));
  }
  for (int axis = 0; axis < 2; ++axis) {
    if (!(scaling.half_range[axis] > 0.0) || !std::isfinite(scaling.centre[axis])) {
      return MakeError(ErrorCode::kInvalidArgument, "surface input scaling is not finite/positive");
    }
  }
  if (!std::ranges::all_of(coefficients, [](double c) { return std::isfinite(c); })) {
    return MakeError(ErrorCode::kInvalidArgument, "surface coefficients are not finite");
  }
  return {};
}

}  // namespace probecal
