#include "speed_evaluator.hpp"

#include <algorithm>
#include <span>

namespace probecal::detail {
namespace {

// Powers of x and y of each term, in the term order of SurfaceBasis.
struct TermPowers {
  int x, y;
};
constexpr auto kTermPowers = [] {
  std::array<TermPowers, kMaxTerms> t{};
  int k = 0;
  for (int d = 0; d <= kMaxSurfaceOrder; ++d) {
    for (int j = 0; j <= d; ++j) t[k++] = {d - j, j};
  }
  return t;
}();

// out[j][i] = sum over terms k, in term order, of coef[j][k] * lx[x_k][i] * ly[y_k][i], for
// i < m (a multiple of kGroup): kGroup samples at a time keeps 4 * kGroup independent sums in
// flight. The AVX2 clone (no FMA, hence the same roundings) is picked at load time where the CPU
// has AVX2.
#if defined(__GNUC__) && defined(__x86_64__) && defined(__ELF__)
__attribute__((target_clones("avx2", "default")))
#endif
void SumTerms(const double (*lx)[kBlock], const double (*ly)[kBlock],
              const double (*coef)[kMaxTerms], int terms, std::size_t m, SurfaceValues& out) {
  for (std::size_t i0 = 0; i0 < m; i0 += kGroup) {
    double acc[kSurfaceOutputCount][kGroup] = {};
    for (int k = 0; k < terms; ++k) {
      const double* px = lx[kTermPowers[k].x] + i0;
      const double* py = ly[kTermPowers[k].y] + i0;
      for (std::size_t i = 0; i < kGroup; ++i) {
        const double basis = px[i] * py[i];
        for (int j = 0; j < kSurfaceOutputCount; ++j) acc[j][i] += coef[j][k] * basis;
      }
    }
    for (int j = 0; j < kSurfaceOutputCount; ++j) std::ranges::copy(acc[j], &out[j][i0]);
  }
}

}  // namespace

SpeedEvaluator::SpeedEvaluator(const SpeedCalibration& speed) : speed_(&speed) {
  if (speed.UsesLocal()) return;
  shared_ = true;
  for (const auto& s : speed.surfaces) {
    order_ = std::max(order_, s.order);
    shared_ = shared_ && s.scaling.centre == speed.surfaces[0].scaling.centre &&
              s.scaling.half_range == speed.surfaces[0].scaling.half_range;
  }
  for (int j = 0; j < kSurfaceOutputCount; ++j) {
    std::ranges::copy(speed.surfaces[j].coefficients, coef_[j]);
  }
}

void SpeedEvaluator::Evaluate(double cp_yaw, double cp_pitch, double* out) const {
  if (speed_->UsesLocal()) {
    speed_->local->Evaluate(cp_yaw, cp_pitch, std::span<double>(out, kSurfaceOutputCount));
  }
  for (int j = 0; j < kSurfaceOutputCount; ++j) {
    if (speed_->methods[j] == SurfaceMethod::kPolynomial) {
      out[j] = speed_->surfaces[j].Evaluate(cp_yaw, cp_pitch);
    }
  }
}

void SpeedEvaluator::EvaluateBlock(const double* x, const double* y, std::size_t m,
                                   SurfaceValues& out) const {
  const InputScaling& sc = speed_->surfaces[0].scaling;
  double lx[kMaxSurfaceOrder + 1][kBlock];  // P_n(x') per sample
  double ly[kMaxSurfaceOrder + 1][kBlock];
  const std::size_t padded = (m + kGroup - 1) / kGroup * kGroup;
  for (std::size_t i = 0; i < padded; ++i) {
    lx[0][i] = 1.0;
    ly[0][i] = 1.0;
    lx[1][i] = i < m ? sc.ScaleX(x[i]) : 0.0;
    ly[1][i] = i < m ? sc.ScaleY(y[i]) : 0.0;
  }
  for (int n = 1; n < order_; ++n) {
    const double a = 2.0 * n + 1.0, b = n, r = 1.0 / (n + 1.0);
    for (std::size_t i = 0; i < padded; ++i) {
      lx[n + 1][i] = (a * lx[1][i] * lx[n][i] - b * lx[n - 1][i]) * r;
      ly[n + 1][i] = (a * ly[1][i] * ly[n][i] - b * ly[n - 1][i]) * r;
    }
  }
  SumTerms(lx, ly, coef_, TermCount(order_), padded, out);
}

}  // namespace probecal::detail
