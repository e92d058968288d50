// A stream's clock from the velocities it shares with the reference (clock_estimation.hpp,
// FitVelocityTie): the INS NED velocity, interpolated to each GPS fix time on the stream clock,
// against the GPS velocity, a constant bias per axis free. The offset is scanned within the
// search width, refined by Brent's method, then offset and drift by Gauss-Newton; the covariance
// from the Jacobian, inflated by the residuals' lag-one autocorrelation.
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "jackknife.hpp"
#include "probecal/core/flight/clock_estimation.hpp"
#include "probecal/core/minimize_scalar.hpp"
#include "probecal/core/signal/resample.hpp"

namespace probecal::flight {
namespace {

class Tie {
 public:
  Tie(std::span<const double> ins_t, std::array<std::span<const double>, 3> ins_v,
      std::vector<double> gps_t, std::array<std::vector<double>, 3> gps_v, double centre)
      : ins_t_(ins_t),
        ins_v_(ins_v),
        gps_t_(std::move(gps_t)),
        gps_v_(std::move(gps_v)),
        centre_(centre) {
    options_.max_gap_s = 0.5;
    options_.input_times_checked = true;  // FitVelocityTie checked them
  }

  int evaluations = 0;
  [[nodiscard]] std::size_t size() const { return gps_t_.size(); }
  // Leave the fixes [first, last) out of Cost (a jackknife sample); Include() takes all again.
  void Exclude(std::size_t first, std::size_t last) {
    skip_first_ = first;
    skip_last_ = last;
  }
  void Include() { skip_first_ = skip_last_ = 0; }
  [[nodiscard]] double centre() const { return centre_; }

  // Residuals (3 per fix, NaN where the INS has no value) for the clock (offset, drift).
  bool Residuals(double offset, double drift_ppm, std::vector<double>& r) {
    ++evaluations;
    const double k = 1e-6 * drift_ppm;
    at_.resize(gps_t_.size());
    for (std::size_t i = 0; i < gps_t_.size(); ++i) {
      at_[i] = (gps_t_[i] - offset + k * centre_) / (1.0 + k);
    }
    r.assign(3 * gps_t_.size(), std::numeric_limits<double>::quiet_NaN());
    for (int a = 0; a < 3; ++a) {
      v_.resize(at_.size());
      if (!signal::ResampleCubicInto(ins_t_, ins_v_[a], at_, options_, v_)) return false;
      for (std::size_t i = 0; i < at_.size(); ++i) r[3 * i + a] = v_[i] - gps_v_[a][i];
    }
    return true;
  }

  // Sum of squares about each axis's mean over the fixes valid on every axis; +inf if < 20.
  double Cost(double offset, double drift_ppm, std::array<double, 3>* bias = nullptr) {
    if (!Residuals(offset, drift_ppm, r_)) return std::numeric_limits<double>::infinity();
    std::array<double, 3> s{}, s2{};
    std::size_t n = 0;
    for (std::size_t i = 0; i < gps_t_.size(); ++i) {
      if (i >= skip_first_ && i < skip_last_) continue;
      if (!std::isfinite(r_[3 * i] + r_[3 * i + 1] + r_[3 * i + 2])) continue;
      for (int a = 0; a < 3; ++a) {
        s[a] += r_[3 * i + a];
        s2[a] += r_[3 * i + a] * r_[3 * i + a];
      }
      ++n;
    }
    if (n < 20) return std::numeric_limits<double>::infinity();
    double cost = 0.0;
    for (int a = 0; a < 3; ++a) {
      const double m = s[a] / static_cast<double>(n);
      if (bias != nullptr) (*bias)[a] = m;
      cost += s2[a] - static_cast<double>(n) * m * m;
    }
    valid_ = n;
    return cost;
  }
  [[nodiscard]] std::size_t valid() const { return valid_; }

 private:
  std::span<const double> ins_t_;
  std::array<std::span<const double>, 3> ins_v_;
  std::vector<double> gps_t_;
  std::array<std::vector<double>, 3> gps_v_;
  double centre_;
  signal::ResampleOptions options_;
  std::vector<double> at_, v_, r_;
  std::size_t valid_ = 0, skip_first_ = 0, skip_last_ = 0;
};

// A centred running mean over `half` samples each side, twice (triangular, zero phase): the
// INS velocity's white noise would otherwise make the interpolant's slope (and so the fit's
// Jacobian) mostly noise, and the GPS velocity is a smooth estimate anyway.
std::vector<double> Smoothed(std::span<const double> x, std::size_t half) {
  std::vector<double> a(x.begin(), x.end()), b(x.size());
  for (int pass = 0; pass < 2; ++pass) {
    double sum = 0.0;
    std::size_t count = 0, lo = 0, hi = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      for (; hi < std::min(a.size(), i + half + 1); ++hi) {
        if (std::isfinite(a[hi])) sum += a[hi], ++count;
      }
      for (; lo + half < i; ++lo) {
        if (std::isfinite(a[lo])) sum -= a[lo], --count;
      }
      b[i] = std::isfinite(a[i]) && count > 0 ? sum / static_cast<double>(count)
                                              : std::numeric_limits<double>::quiet_NaN();
    }
    std::swap(a, b);
  }
  return a;
}

}  // namespace

Result<VelocityTieFit> FitVelocityTie(std::span<const double> ins_t, std::span<const double> ins_vn,
                                      std::span<const double> ins_ve,
                                      std::span<const double> ins_vd, std::span<const double> gps_t,
                                      std::span<const double> gps_vn,
                                      std::span<const double> gps_ve,
                                      std::span<const double> gps_vd, double initial_offset_s,
                                      double search_half_width_s, std::optional<double> drift) {
  if (ins_t.size() < 8 || ins_vn.size() != ins_t.size() || ins_ve.size() != ins_t.size() ||
      ins_vd.size() != ins_t.size() || gps_vn.size() != gps_t.size() ||
      gps_ve.size() != gps_t.size() || gps_vd.size() != gps_t.size() ||
      !(search_half_width_s > 0.0) || !std::isfinite(initial_offset_s)) {
    return MakeError(ErrorCode::kInvalidArgument, "velocity tie: bad arguments");
  }
  if (auto ok = signal::CheckIncreasingTimes(ins_t, "INS time"); !ok) {
    return std::unexpected(ok.error());
  }
  // The fixes inside the INS record under every offset of the search.
  std::vector<double> t;
  std::array<std::vector<double>, 3> v;
  double sum = 0.0;
  for (std::size_t i = 0; i < gps_t.size(); ++i) {
    const double s = gps_t[i] - initial_offset_s;
    if (!std::isfinite(gps_t[i] + gps_vn[i] + gps_ve[i] + gps_vd[i])) continue;
    if (s - search_half_width_s < ins_t.front() || s + search_half_width_s > ins_t.back()) continue;
    if (!t.empty() && !(gps_t[i] > t.back())) continue;
    t.push_back(gps_t[i]);
    v[0].push_back(gps_vn[i]);
    v[1].push_back(gps_ve[i]);
    v[2].push_back(gps_vd[i]);
    sum += s;
  }
  if (t.size() < 20) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "velocity tie: only " + std::to_string(t.size()) +
                         " GPS fixes fall inside the INS record under the guessed offset");
  }
  const double centre = sum / static_cast<double>(t.size());
  const double interval = (ins_t.back() - ins_t.front()) / static_cast<double>(ins_t.size() - 1);
  const auto half = static_cast<std::size_t>(std::max(0.0, std::round(0.05 / interval)));
  const std::vector<double> sn = Smoothed(ins_vn, half), se = Smoothed(ins_ve, half),
                            sd = Smoothed(ins_vd, half);
  Tie tie(ins_t, {sn, se, sd}, std::move(t), std::move(v), centre);
  const double d0 = drift.value_or(0.0);
  // Scan, then Brent's method around the best.
  const double step = std::clamp(search_half_width_s / 200.0, 0.002, 0.05);
  double best = initial_offset_s, best_cost = std::numeric_limits<double>::infinity();
  for (double d = initial_offset_s - search_half_width_s;
       d <= initial_offset_s + search_half_width_s + 1e-12; d += step) {
    const double c = tie.Cost(d, d0);
    if (c < best_cost) {
      best_cost = c;
      best = d;
    }
  }
  if (!std::isfinite(best_cost)) {
    return MakeError(ErrorCode::kNumerical, "velocity tie: no offset with enough valid fixes");
  }
  best = numeric::BrentMinimum([&](double d) { return tie.Cost(d, d0); }, best - step, best + step,
                               1e-6);
  // Gauss-Newton in (offset, drift) with the biases; numerical Jacobian.
  double offset = best, drift_ppm = d0;
  const bool drift_free = !drift;
  std::vector<double> r0, rp, rm;
  Eigen::MatrixXd cov;
  double sigma2 = 0.0;
  std::array<double, 3> bias{};
  for (int iteration = 0; iteration < 6; ++iteration) {
    tie.Cost(offset, drift_ppm, &bias);
    tie.Residuals(offset, drift_ppm, r0);
    const int p = (drift_free ? 2 : 1) + 3;
    std::vector<std::size_t> rows;
    for (std::size_t i = 0; i < r0.size(); i += 3) {
      if (std::isfinite(r0[i] + r0[i + 1] + r0[i + 2])) rows.push_back(i);
    }
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(3 * rows.size()), p);
    Eigen::VectorXd e(static_cast<Eigen::Index>(3 * rows.size()));
    const auto fill = [&](int c, double h, double dd, double ddrift) {
      tie.Residuals(offset + dd, drift_ppm + ddrift, rp);
      tie.Residuals(offset - dd, drift_ppm - ddrift, rm);
      for (std::size_t k = 0; k < rows.size(); ++k) {
        for (int a = 0; a < 3; ++a) {
          const double d = (rp[rows[k] + a] - rm[rows[k] + a]) / (2.0 * h);
          J(static_cast<Eigen::Index>(3 * k + a), c) = std::isfinite(d) ? d : 0.0;
        }
      }
    };
    fill(0, 1e-3, 1e-3, 0.0);
    if (drift_free) fill(1, 1.0, 0.0, 1.0);
    double lag1 = 0.0, sum2 = 0.0;
    for (std::size_t k = 0; k < rows.size(); ++k) {
      for (int a = 0; a < 3; ++a) {
        const auto row = static_cast<Eigen::Index>(3 * k + a);
        J(row, p - 3 + a) = -1.0;
        e(row) = r0[rows[k] + a] - bias[a];
        sum2 += e(row) * e(row);
        if (k > 0) lag1 += e(row) * (r0[rows[k - 1] + a] - bias[a]);
      }
    }
    // d residual / d parameter: the model is v_ins(s(offset, drift)) - v_gps - bias.
    const Eigen::VectorXd delta = J.colPivHouseholderQr().solve(-e);
    offset += delta(0);
    if (drift_free) drift_ppm += delta(1);
    const double rho = sum2 > 0.0 ? std::clamp(lag1 / sum2, 0.0, 0.95) : 0.0;
    sigma2 = sum2 / std::max(1.0, static_cast<double>(e.size() - p)) * (1.0 + rho) / (1.0 - rho);
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(J.transpose() * J);
    cov = sigma2 * cod.pseudoInverse();
    if (std::abs(delta(0)) < 1e-7 && (!drift_free || std::abs(delta(1)) < 1e-4)) break;
  }
  // A jackknife over sixteen groups of fixes, offset (and a free drift) refitted: slow velocity
  // errors show as their disagreement, which the residuals' lag-one correlation does not see.
  double jackknife = 0.0, jackknife_drift = 0.0;
  {
    constexpr std::size_t kGroups = 16;
    const double reach = std::max(0.005, 5.0 * std::sqrt(std::max(0.0, cov(0, 0))));
    std::vector<double> offsets, drifts;
    for (std::size_t k = 0; k < kGroups; ++k) {
      tie.Exclude(k * tie.size() / kGroups, (k + 1) * tie.size() / kGroups);
      const auto [o, d] = detail::NewtonRefit([&](double a, double b) { return tie.Cost(a, b); },
                                              offset, drift_ppm, drift_free, reach);
      offsets.push_back(o);
      drifts.push_back(d);
    }
    tie.Include();
    jackknife = detail::JackknifeStandardError(offsets);
    if (drift_free) jackknife_drift = detail::JackknifeStandardError(drifts);
  }
  VelocityTieFit out;
  out.clock.offset_s = offset;
  out.clock.drift_ppm = drift_ppm;
  out.clock.centre_s = tie.centre();
  out.clock.offset_sigma_s = std::max(std::sqrt(std::max(0.0, cov(0, 0))), jackknife);
  out.clock.drift_sigma_ppm =
      drift_free ? std::max(std::sqrt(std::max(0.0, cov(1, 1))), jackknife_drift) : 0.0;
  const double cost = tie.Cost(offset, drift_ppm);
  out.clock.samples = tie.valid();
  out.residual_rms_mps =
      std::sqrt(cost / (3.0 * static_cast<double>(std::max<std::size_t>(1, tie.valid()))));
  out.evaluations = tie.evaluations;
  return out;
}

}  // namespace probecal::flight
