// Private to probecal::core: the four surfaces of one calibrated speed, evaluated a block of
// samples at a time for ApplyCalibration. Polynomial surfaces sharing one input scaling (as
// fitted ones do) go through one Legendre basis per block with zero-padded coefficients; local
// surfaces and mixed scalings one point at a time.
#pragma once

#include <array>
#include <cstddef>

#include "probecal/core/polynomial_surface.hpp"
#include "probecal/core/probe_calibration.hpp"

namespace probecal::detail {

// Samples per block (ApplyCalibration works through its input block by block).
inline constexpr std::size_t kBlock = 64;
// Samples whose surface sums stay in registers together (a multiple of the vector width).
inline constexpr std::size_t kGroup = 8;
static_assert(kBlock % kGroup == 0);
inline constexpr int kMaxTerms = TermCount(kMaxSurfaceOrder);

using SurfaceValues = std::array<std::array<double, kBlock>, kSurfaceOutputCount>;

class SpeedEvaluator {
 public:
  explicit SpeedEvaluator(const SpeedCalibration& speed);

  // EvaluateBlock applies (else Evaluate).
  [[nodiscard]] bool Blockwise() const { return shared_; }

  // All outputs at one point.
  void Evaluate(double cp_yaw, double cp_pitch, double* out) const;

  // out[j][i] at the m <= kBlock points (x[i], y[i]). The arithmetic of SurfaceBasis and a dot
  // product per output, except that the Legendre recurrence multiplies by 1 / (n + 1).
  void EvaluateBlock(const double* x, const double* y, std::size_t m, SurfaceValues& out) const;

 private:
  const SpeedCalibration* speed_;
  bool shared_ = false;
  int order_ = 0;
  double coef_[kSurfaceOutputCount][kMaxTerms] = {};
};

}  // namespace probecal::detail
