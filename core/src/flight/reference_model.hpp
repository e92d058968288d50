// The model of FitReferenceResponse (internal to core/src/flight): the stream's signal through a
// first-order lag (and read later by the pitot's distance behind the probe), the reference
// records' window means of it under a trial clock, and the residual sum of squares with the
// scale and bias fitted (variable projection); records of one block can be left out (jackknife).
#pragma once

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <vector>

#include "probecal/core/minimize_scalar.hpp"
#include "uniform_signal.hpp"

namespace probecal::flight::detail {

// The stream's signal through the lag, and its running integral for the window means.
class LaggedSignal {
 public:
  // pitot_behind_m: the reference sees the airspeed field this far behind the probe tip, so it
  // holds the signal of (distance / airspeed) earlier, x being the airspeed itself.
  LaggedSignal(double t0, double dt, std::span<const double> x, double pitot_behind_m = 0.0)
      : signal_(t0, dt, x) {
    if (pitot_behind_m != 0.0) {
      const std::vector<double>& v = signal_.values();
      delayed_.resize(v.size());
      for (std::size_t i = 0; i < v.size(); ++i) {
        const double speed = std::max(v[i], 1.0);
        delayed_[i] = signal_.At(t0 + static_cast<double>(i) * dt - pitot_behind_m / speed);
      }
    }
  }

  [[nodiscard]] bool Usable() const { return signal_.Usable(); }
  [[nodiscard]] double Start() const { return signal_.Start(); }
  [[nodiscard]] double End() const { return signal_.End(); }
  [[nodiscard]] bool Clean(double a, double b) const { return signal_.Clean(a, b); }

  // Ramp-invariant first-order lag (exact for a signal linear between samples).
  void SetTimeConstant(double tau) {
    if (tau == tau_) return;
    tau_ = tau;
    const std::vector<double>& x = delayed_.empty() ? signal_.values() : delayed_;
    const double dt = signal_.dt();
    const std::size_t n = x.size();
    z_.resize(n);
    integral_.resize(n);
    z_[0] = x[0];
    integral_[0] = 0.0;
    // The filter and its running integral in one pass (two independent recurrences).
    const bool lagged = tau > 1e-9;
    const double e = lagged ? std::exp(-dt / tau) : 0.0;
    const double g = lagged ? tau / dt * (1.0 - e) : 0.0;
    const double a = 1.0 - g, b = g - e;
    double z = x[0], sum = 0.0;
    for (std::size_t i = 1; i < n; ++i) {
      const double next = lagged ? e * z + a * x[i] + b * x[i - 1] : x[i];
      sum += 0.5 * dt * (next + z);
      z = next;
      z_[i] = z;
      integral_[i] = sum;
    }
  }

  [[nodiscard]] double Point(double s) const { return CatmullRom(z_, Index(s)); }
  // The mean over [a, b] (a < b).
  [[nodiscard]] double Mean(double a, double b) const {
    return (CatmullRom(integral_, Index(b)) - CatmullRom(integral_, Index(a))) / (b - a);
  }

 private:
  [[nodiscard]] double Index(double s) const { return (s - signal_.t0()) / signal_.dt(); }
  UniformSignal signal_;
  double tau_ = -1.0;
  std::vector<double> delayed_, z_, integral_;
};

struct Params {
  double offset = 0.0, drift_ppm = 0.0, tau = 0.0;
};

class Problem {
 public:
  Problem(LaggedSignal& signal, std::vector<double> t, std::vector<double> y,
          std::vector<double> window, double centre)
      : signal_(signal),
        t_(std::move(t)),
        y_(std::move(y)),
        window_(std::move(window)),
        centre_(centre) {}

  // Leave the records [first, last) out of Rss (a jackknife sample); Include() takes all again.
  void Exclude(std::size_t first, std::size_t last) {
    skip_first_ = first;
    skip_last_ = last;
  }
  void Include() { skip_first_ = skip_last_ = 0; }
  // Every stride-th record only (a scan for the basin; 1: all).
  void SetStride(std::size_t stride) { stride_ = std::max<std::size_t>(1, stride); }

  [[nodiscard]] std::size_t size() const { return t_.size(); }
  [[nodiscard]] double centre() const { return centre_; }
  int evaluations = 0;

  // The modelled signal at each record.
  void Model(const Params& p, std::vector<double>& w) {
    ++evaluations;
    signal_.SetTimeConstant(p.tau);
    const double k = 1e-6 * p.drift_ppm;
    w.resize(t_.size());
    for (std::size_t i = 0; i < t_.size(); i += stride_) {
      const double s = (t_[i] - p.offset + k * centre_) / (1.0 + k);
      w[i] = window_[i] > 0.0 ? signal_.Mean(s - window_[i] / (1.0 + k), s) : signal_.Point(s);
    }
  }

  // Residual sum of squares with the best scale and bias; +inf for a negative scale.
  double Rss(const Params& p, double* scale = nullptr, double* bias = nullptr) {
    Model(p, w_);
    double wm = 0.0, ym = 0.0, n = 0.0;
    for (std::size_t i = 0; i < w_.size(); i += stride_) {
      if (i >= skip_first_ && i < skip_last_) continue;
      wm += w_[i];
      ym += y_[i];
      n += 1.0;
    }
    wm /= n;
    ym /= n;
    double sxx = 0.0, sxy = 0.0, syy = 0.0;
    for (std::size_t i = 0; i < w_.size(); i += stride_) {
      if (i >= skip_first_ && i < skip_last_) continue;
      const double a = w_[i] - wm, b = y_[i] - ym;
      sxx += a * a;
      sxy += a * b;
      syy += b * b;
    }
    syy_ = syy;
    if (!(sxx > 0.0) || !(sxy > 0.0)) return std::numeric_limits<double>::infinity();
    if (scale != nullptr) *scale = sxy / sxx;
    if (bias != nullptr) *bias = ym - sxy / sxx * wm;
    return syy - sxy * sxy / sxx;
  }

  // The total sum of squares of the last Rss.
  [[nodiscard]] double Syy() const { return syy_; }
  [[nodiscard]] const std::vector<double>& y() const { return y_; }

 private:
  LaggedSignal& signal_;
  std::vector<double> t_, y_, window_;
  double centre_, syy_ = 0.0;
  std::size_t skip_first_ = 0, skip_last_ = 0, stride_ = 1;
  std::vector<double> w_;
};

struct Trial {
  Problem* problem;
  Params base;
  bool tau_free, drift_free;
};

inline double NelderMeadObjective(unsigned /*n*/, const double* v, double* /*grad*/, void* data) {
  auto* t = static_cast<Trial*>(data);
  Params p = t->base;
  unsigned k = 0;
  p.offset = v[k++];
  if (t->tau_free) p.tau = v[k++];
  if (t->drift_free) p.drift_ppm = v[k++];
  const double r = t->problem->Rss(p);
  return std::isfinite(r) ? r : 1e300;
}

}  // namespace probecal::flight::detail
