// Initial guesses for the step-response fit. The step size comes from the median levels before and
// after the step; crossing times of 10, 50 and 90 % of it and the first peak give the rest:
//   underdamped (visible overshoot M): zeta = -ln M / sqrt(pi^2 + ln^2 M), and wn from the time
//     between the 50 % crossing and the peak (both known multiples of 1 / wn for that zeta);
//   otherwise: zeta from the shape ratio (t90 - t50) / (t50 - t10), wn from t90 - t10.
// The onset is the 10 % crossing minus the model's own 10 % time. Both estimates are returned as
// starts when they exist; the fit keeps the better end point.
#include "step_response_guess.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>

namespace probecal::step_guess {
namespace {

constexpr double kPi = std::numbers::pi;

// Smallest dimensionless time y > 0 with s(y) = level (0 < level < 1), by bisection. Below the
// first peak (underdamped) or anywhere (zeta >= 1) s is increasing, so the root is unique there.
double CrossingTime(double level, double zeta) {
  const double peak = zeta < 1.0 ? kPi / std::sqrt(1.0 - zeta * zeta) : 1e300;
  double hi = 1.0;
  while (hi < peak && UnitStepTermsAt(hi, zeta).s < level && hi < 1e12) hi *= 2.0;
  hi = std::min(hi, peak);
  double lo = 0.0;
  for (int i = 0; i < 200 && hi - lo > 1e-13 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (UnitStepTermsAt(mid, zeta).s < level ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double Median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  double m = *mid;
  if (v.size() % 2 == 0) m = 0.5 * (m + *std::max_element(v.begin(), mid));
  return m;
}

double MedianOf(std::span<const double> y, std::size_t begin, std::size_t end) {
  return Median(std::vector<double>(y.begin() + static_cast<std::ptrdiff_t>(begin),
                                    y.begin() + static_cast<std::ptrdiff_t>(end)));
}

// Centred moving average of odd width w (narrower at the ends).
std::vector<double> Smooth(const std::vector<double>& z, std::size_t w) {
  if (w <= 1) return z;
  const std::size_t h = w / 2;
  std::vector<double> out(z.size());
  for (std::size_t k = 0; k < z.size(); ++k) {
    const std::size_t lo = k >= h ? k - h : 0;
    const std::size_t hi = std::min(z.size() - 1, k + h);
    double sum = 0.0;
    for (std::size_t j = lo; j <= hi; ++j) sum += z[j];
    out[k] = sum / static_cast<double>(hi - lo + 1);
  }
  return out;
}

// Time where z crosses `level` between samples k - 1 and k (linear interpolation).
double CrossAt(std::span<const double> t, const std::vector<double>& z, std::size_t k,
               double level) {
  const double dz = z[k] - z[k - 1];
  const double f = dz != 0.0 ? std::clamp((level - z[k - 1]) / dz, 0.0, 1.0) : 0.5;
  return t[k - 1] + f * (t[k] - t[k - 1]);
}

// The shape ratio (y90 - y50) / (y50 - y10) of the model for one zeta.
double ShapeRatio(double zeta) {
  const double y10 = CrossingTime(0.1, zeta);
  const double y50 = CrossingTime(0.5, zeta);
  const double y90 = CrossingTime(0.9, zeta);
  return (y90 - y50) / (y50 - y10);
}

// zeta with ShapeRatio(zeta) = ratio on [lo, hi] by bisection (the ratio increases with zeta).
double ZetaFromShape(double ratio, double lo, double hi) {
  if (ratio <= ShapeRatio(lo)) return lo;
  if (ratio >= ShapeRatio(hi)) return hi;
  for (int i = 0; i < 60; ++i) {
    const double mid = std::sqrt(lo * hi);
    (ShapeRatio(mid) < ratio ? lo : hi) = mid;
  }
  return std::sqrt(lo * hi);
}

struct Crossings {
  std::size_t i10 = 0;  // first sample at or above 10 % (of the rise that reaches 50 %)
  std::size_t i50 = 0;
  double t10 = 0.0, t50 = 0.0, t90 = std::numeric_limits<double>::quiet_NaN();
};

// Crossings of the normalised, smoothed response z (0 before, 1 after). The 50 % crossing must
// hold for three samples; the 10 % crossing is the last one before it.
std::optional<Crossings> FindCrossings(std::span<const double> t, const std::vector<double>& z) {
  Crossings c;
  const std::size_t n = z.size();
  std::size_t k = 1;
  for (; k < n; ++k) {
    bool held = true;
    for (std::size_t j = k; j < std::min(n, k + 3); ++j) held = held && z[j] >= 0.5;
    if (held) break;
  }
  if (k >= n) return std::nullopt;
  c.i50 = k;
  c.t50 = CrossAt(t, z, k, 0.5);
  std::size_t j = k;
  while (j > 0 && z[j - 1] >= 0.1) --j;
  if (j == 0) return std::nullopt;
  c.i10 = j;
  c.t10 = CrossAt(t, z, j, 0.1);
  for (j = k; j < n && z[j] < 0.9; ++j) {
  }
  if (j < n) c.t90 = CrossAt(t, z, j, 0.9);
  return c;
}

}  // namespace

double NoiseSigma(std::span<const double> y) {
  if (y.size() < 3) return 0.0;
  std::vector<double> d2(y.size() - 2);
  for (std::size_t k = 0; k + 2 < y.size(); ++k) d2[k] = y[k + 2] - 2.0 * y[k + 1] + y[k];
  const double med = Median(d2);
  for (double& d : d2) d = std::abs(d - med);
  return 1.4826 * Median(d2) / std::sqrt(6.0);
}

Result<StepGuess> GuessStepParameters(std::span<const double> t, std::span<const double> y,
                                      const StepFitOptions& options) {
  const std::size_t n = y.size();
  StepGuess g;
  g.noise = NoiseSigma(y);
  std::vector<double> dt(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k) dt[k] = t[k + 1] - t[k];
  g.sample_rate_hz = 1.0 / Median(dt);

  // Levels: the first 5 % and the last 20 % of the record, refined below once the step is found.
  double pre = MedianOf(y, 0, std::max<std::size_t>(3, n / 20));
  const double post = MedianOf(y, n - std::max<std::size_t>(3, n / 5), n);
  auto no_step = [&](double step) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "no detectable step: the levels before and after differ by " +
                         std::to_string(step) + " (noise sigma " + std::to_string(g.noise) +
                         ", at least " + std::to_string(options.min_step_to_noise) +
                         " sigma needed)");
  };
  const double scale = std::max({std::abs(pre), std::abs(post), 1e-300});
  auto detectable = [&](double step) {
    return std::abs(step) > options.min_step_to_noise * g.noise && std::abs(step) > 1e-12 * scale;
  };
  if (!detectable(post - pre)) return no_step(post - pre);

  std::optional<Crossings> c;
  std::vector<double> z(n);
  for (int pass = 0; pass < 2; ++pass) {
    const double step = post - pre;
    const std::size_t width = g.noise > 0.002 * std::abs(step) ? 5 : 1;
    for (std::size_t k = 0; k < n; ++k) z[k] = (y[k] - pre) / step;
    z = Smooth(z, width);
    c = FindCrossings(t, z);
    if (!c) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "no detectable step: the record needs samples before the response rises "
                       "through 10 % and after it passes 50 % of the step");
    }
    // Second pass: the level before the step from everything well ahead of the rise.
    const std::size_t rise = c->i50 - c->i10 + 1;
    if (pass == 0 && c->i10 > 2 * rise + 3) {
      pre = MedianOf(y, 0, c->i10 - 2 * rise);
      if (!detectable(post - pre)) return no_step(post - pre);
    } else {
      break;
    }
  }
  if (c->i10 < 3) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "no samples before the step: the record must start (at least 3 samples) "
                     "before the response leaves its initial level");
  }
  const double step = post - pre;

  // The first peak after the 50 % crossing (parabolic refinement of its time).
  std::size_t kp = c->i50;
  for (std::size_t k = c->i50; k < n; ++k) {
    if (z[k] > z[kp]) kp = k;
  }
  double tp = t[kp];
  if (kp > 0 && kp + 1 < n) {
    const double a = z[kp - 1], b = z[kp], d = z[kp + 1];
    const double den = a - 2.0 * b + d;
    if (den < 0.0) tp += std::clamp(0.5 * (a - d) / den, -1.0, 1.0) * 0.5 * (t[kp + 1] - t[kp - 1]);
  }
  const double overshoot = z[kp] - 1.0;
  const double resolvable = std::max(0.01, 5.0 * g.noise / std::abs(step));

  auto make = [&](double zeta, double wn) {
    StepResponseParams p;
    p.initial_level = pre;
    p.step = step;
    p.damping_ratio = zeta;
    p.natural_frequency_hz = wn / (2.0 * kPi);
    p.delay_s = c->t10 - CrossingTime(0.1, zeta) / wn - options.step_time_s;
    return p;
  };
  auto usable = [](double zeta, double wn) {
    return std::isfinite(zeta) && std::isfinite(wn) && zeta > 0.0 && wn > 0.0;
  };
  std::vector<StepResponseParams> from_peak, from_shape;
  if (overshoot > resolvable && tp > c->t50) {
    const double ln_m = std::log(std::min(overshoot, 0.999));
    const double zeta = -ln_m / std::sqrt(kPi * kPi + ln_m * ln_m);
    const double wn =
        (kPi / std::sqrt(1.0 - zeta * zeta) - CrossingTime(0.5, zeta)) / (tp - c->t50);
    if (usable(zeta, wn)) from_peak.push_back(make(zeta, wn));
  }
  if (std::isfinite(c->t90) && c->t90 > c->t50 && c->t50 > c->t10) {
    const double zeta = ZetaFromShape((c->t90 - c->t50) / (c->t50 - c->t10), 0.3, 50.0);
    const double wn = (CrossingTime(0.9, zeta) - CrossingTime(0.1, zeta)) / (c->t90 - c->t10);
    if (usable(zeta, wn)) from_shape.push_back(make(zeta, wn));
  }
  g.starts = from_peak;
  g.starts.insert(g.starts.end(), from_shape.begin(), from_shape.end());
  if (g.starts.empty()) {
    // Neither estimate: a critically damped guess from the 10-50 % time.
    const double wn = (CrossingTime(0.5, 1.0) - CrossingTime(0.1, 1.0)) /
                      std::max(c->t50 - c->t10, 1.0 / g.sample_rate_hz);
    g.starts.push_back(make(1.0, wn));
  }
  g.onset_s = g.starts.front().delay_s + options.step_time_s;
  return g;
}

}  // namespace probecal::step_guess
