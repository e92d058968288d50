// The second-order step model and its derivatives, its -3 dB bandwidth, and the synthetic step
// test used by the tests and by `probecal step-response --simulate`.
//
// With y = wn x (dimensionless time since the onset), u = (1 - zeta^2) y^2 and E = exp(-zeta y):
//   s        = 1 - E [C(u) + zeta y S(u)]
//   ds/dy    = y E S(u)                        (the impulse response / wn)
//   ds/dzeta = 2 y^3 E S'(u)
//   C(u) = cos(sqrt u),  S(u) = sin(sqrt u) / sqrt u,   S'(u) = (C - S) / (2 u)   (u > 0)
//   C(u) = cosh(sqrt -u), S(u) = sinh(sqrt -u) / sqrt -u                          (u < 0)
// C, S and S' are entire functions of u, so near u = 0 (zeta near 1, or just after the onset) they
// are summed as power series: no division by sqrt(1 - zeta^2), derivatives finite through
// zeta = 1. For large overdamped |u| the two real exponentials are formed directly (the slow rate
// zeta - b as 1 / (zeta + b), b = sqrt(zeta^2 - 1)), so E cosh(b y) never overflows.
#include <cmath>
#include <numbers>
#include <string>

#include "probecal/core/step_response_fit.hpp"

namespace probecal {
namespace {

// splitmix64: tiny, portable, the same sequence on every platform.
std::uint64_t NextRandom(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Uniform in (0, 1): 53 random bits, never exactly 0.
double NextUniform(std::uint64_t& state) {
  return (static_cast<double>(NextRandom(state) >> 11) + 0.5) * 0x1.0p-53;
}

// Standard normal deviates by Box-Muller, two per pair of uniforms (std::normal_distribution
// differs between standard libraries; this does not).
class Gaussian {
 public:
  explicit Gaussian(std::uint64_t seed) : state_(seed) {}
  double Next() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double r = std::sqrt(-2.0 * std::log(NextUniform(state_)));
    const double phi = 2.0 * std::numbers::pi * NextUniform(state_);
    spare_ = r * std::sin(phi);
    has_spare_ = true;
    return r * std::cos(phi);
  }

 private:
  std::uint64_t state_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

// |u| below which C, S and S' are summed as series.
constexpr double kSeriesLimit = 0.1;

constexpr double Factorial(int n) { return n <= 1 ? 1.0 : n * Factorial(n - 1); }

}  // namespace

UnitStepTerms UnitStepTermsAt(double y, double zeta) {
  UnitStepTerms r;
  if (!(y > 0.0)) return r;
  const double u = (1.0 - zeta * zeta) * y * y;
  double ec = 0.0, es = 0.0, esp = 0.0;  // E C, E S, E S'
  if (std::abs(u) < kSeriesLimit) {
    // C = sum (-u)^k / (2k)!, S = sum (-u)^k / (2k+1)! (Horner) and S' = -sum_k>=1 k (-u)^(k-1) /
    // (2k+1)!, to k = 8: truncation below 1e-19 for |u| < 0.1.
    double c = 1.0, sn = 1.0, sp = 0.0;
    for (int k = 8; k >= 1; --k) {
      c = 1.0 - u * c / ((2.0 * k - 1.0) * (2.0 * k));
      sn = 1.0 - u * sn / ((2.0 * k) * (2.0 * k + 1.0));
    }
    double power = 1.0;  // (-u)^(k-1)
    for (int k = 1; k <= 8; ++k) {
      sp -= k * power / Factorial(2 * k + 1);
      power *= -u;
    }
    const double e = std::exp(-zeta * y);
    ec = e * c;
    es = e * sn;
    esp = e * sp;
  } else if (u > 0.0) {
    const double w = std::sqrt(u);
    const double e = std::exp(-zeta * y);
    const double c = std::cos(w), sn = std::sin(w) / w;
    ec = e * c;
    es = e * sn;
    esp = e * (c - sn) / (2.0 * u);
  } else {
    const double b = std::sqrt(zeta * zeta - 1.0);
    const double a = std::exp(-y / (zeta + b));  // exp(-(zeta - b) y)
    const double m = std::expm1(-2.0 * b * y);   // exp(-2 b y) - 1, in (-1, 0)
    ec = 0.5 * a * (2.0 + m);
    es = -a * m / (2.0 * b * y);
    esp = (ec - es) / (2.0 * u);
  }
  r.s = 1.0 - (ec + zeta * y * es);
  r.ds_dy = y * es;
  r.ds_dzeta = 2.0 * y * y * y * esp;
  return r;
}

double UnitStepResponse(double x_s, double natural_frequency_hz, double damping_ratio) {
  return UnitStepTermsAt(2.0 * std::numbers::pi * natural_frequency_hz * x_s, damping_ratio).s;
}

double StepResponseModel(double t_s, const StepResponseParams& p, double step_time_s) {
  return p.initial_level + p.step * UnitStepResponse(t_s - step_time_s - p.delay_s,
                                                     p.natural_frequency_hz, p.damping_ratio);
}

double Bandwidth3dBHz(double natural_frequency_hz, double damping_ratio) {
  // |H|^2 = 1 / ((1 - r^2)^2 + (2 zeta r)^2) = 1/2  =>  r^2 = a + sqrt(a^2 + 1), a = 1 - 2 zeta^2.
  const double a = 1.0 - 2.0 * damping_ratio * damping_ratio;
  // a + sqrt(a^2 + 1) written as 1 / (sqrt(a^2 + 1) - a) when a < 0 (no cancellation).
  const double root = std::sqrt(a * a + 1.0);
  const double r2 = a >= 0.0 ? a + root : 1.0 / (root - a);
  return natural_frequency_hz * std::sqrt(r2);
}

Result<StepRecord> SimulateStepResponse(const StepResponseParams& params, double rate_hz,
                                        double duration_s, double step_time_s, double noise_rms,
                                        std::uint64_t seed) {
  if (!(params.natural_frequency_hz > 0.0) || !std::isfinite(params.natural_frequency_hz)) {
    return MakeError(ErrorCode::kInvalidArgument, "natural frequency must be a finite value > 0");
  }
  if (!(params.damping_ratio > 0.0) || !std::isfinite(params.damping_ratio)) {
    return MakeError(ErrorCode::kInvalidArgument, "damping ratio must be a finite value > 0");
  }
  if (!std::isfinite(params.initial_level) || !std::isfinite(params.step) ||
      !std::isfinite(params.delay_s)) {
    return MakeError(ErrorCode::kInvalidArgument, "initial level, step and delay must be finite");
  }
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) {
    return MakeError(ErrorCode::kInvalidArgument, "sample rate must be a finite value > 0");
  }
  if (!(duration_s > 0.0) || !std::isfinite(duration_s)) {
    return MakeError(ErrorCode::kInvalidArgument, "duration must be a finite value > 0");
  }
  if (!std::isfinite(step_time_s)) {
    return MakeError(ErrorCode::kInvalidArgument, "step time must be finite");
  }
  if (!(noise_rms >= 0.0) || !std::isfinite(noise_rms)) {
    return MakeError(ErrorCode::kInvalidArgument, "noise rms must be a finite value >= 0");
  }
  const double count = std::round(duration_s * rate_hz);
  if (count < 2.0 || count > 1e8) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "duration x rate must give between 2 and 1e8 samples");
  }
  const auto n = static_cast<std::size_t>(count);
  StepRecord r;
  r.source = "simulator";
  r.step_time_s = step_time_s;
  r.time_s.resize(n);
  r.value.resize(n);
  Gaussian noise(seed);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / rate_hz;
    r.time_s[k] = t;
    r.value[k] = StepResponseModel(t, params, step_time_s) + noise_rms * noise.Next();
  }
  return r;
}

}  // namespace probecal
