// The probe's clock from the INS through the wind triangle (clock_estimation.hpp,
// FitAirspeedTie). With the probe's airspeed x read at the trial clock, each block of samples
// (about 50 ms, means of the squares) gives one row of the linear model
//     |G|^2 = b x^2 + 2 G.W_k - c_k,     c_k = |W_k|^2 taken free,
// with the wind W_k constant over window k; the offset (and drift) minimise the residual sum of
// squares with b, W_k, c_k solved at every trial (variable projection). A scan, Brent's method
// and Nelder-Mead find the minimum; its curvature, inflated by the residuals' lag-one
// autocorrelation, gives the uncertainty.
#include <nlopt.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "jackknife.hpp"
#include "probecal/core/flight/clock_estimation.hpp"
#include "probecal/core/minimize_scalar.hpp"
#include "uniform_signal.hpp"

namespace probecal::flight {
namespace {

struct Block {
  std::size_t first = 0, count = 0;  // reference samples
  int window = 0;
  double g2 = 0.0, gn = 0.0, ge = 0.0, gd = 0.0;  // means
};

class Tie {
 public:
  // step: the reference samples' spacing. A block's mean of x^2 is read from the running
  // integral of x^2 over the span its samples cover (two interpolations instead of one per
  // sample: the same mean for an airspeed, a fifth of the work).
  Tie(const detail::UniformSignal& x, std::span<const double> t, std::vector<Block> blocks,
      int windows, double centre, double step)
      : x_(x), t_(t), blocks_(std::move(blocks)), windows_(windows), centre_(centre), step_(step) {
    const std::vector<double>& v = x_.values();
    integral_.resize(v.size());
    double sum = 0.0;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (i > 0) sum += 0.5 * (v[i] * v[i] + v[i - 1] * v[i - 1]);
      integral_[i] = sum;
    }
    Prepare();
  }

  int evaluations = 0;
  [[nodiscard]] double centre() const { return centre_; }
  [[nodiscard]] std::size_t size() const { return blocks_.size(); }
  // Leave the blocks [first, last) out (a jackknife sample); Include() takes all again.
  void Exclude(std::size_t first, std::size_t last) {
    skip_first_ = first;
    skip_last_ = last;
    Prepare();
  }
  void Include() { Exclude(0, 0); }
  [[nodiscard]] int parameters() const { return 1 + 4 * windows_; }

  // The residual sum of squares at a clock; `residuals` (per block) and the scale on request.
  // The unknowns (b, and W_k, c_k per window) by the normal equations in their block structure:
  // a window's 4 x 4 block does not depend on the clock (precomputed and factorised), only the
  // couplings with b do, so b comes from its Schur complement and each window from its block.
  double Rss(double offset, double drift_ppm, std::vector<double>* residuals = nullptr,
             double* scale = nullptr) {
    ++evaluations;
    const double k = 1e-6 * drift_ppm;
    rows_.resize(blocks_.size());
    std::vector<Eigen::Vector4d>& coupling = coupling_;
    coupling.assign(static_cast<std::size_t>(windows_), Eigen::Vector4d::Zero());
    double a00 = 0.0, r0 = 0.0;
    for (std::size_t b = 0; b < blocks_.size(); ++b) {
      if (b >= skip_first_ && b < skip_last_) continue;
      const Block& blk = blocks_[b];
      const double lo = t_[blk.first] - 0.5 * step_;
      const double hi = t_[blk.first + blk.count - 1] + 0.5 * step_;
      const double u_lo = ((lo - offset + k * centre_) / (1.0 + k) - x_.t0()) / x_.dt();
      const double u_hi = ((hi - offset + k * centre_) / (1.0 + k) - x_.t0()) / x_.dt();
      const double x2 =
          (detail::CatmullRom(integral_, u_hi) - detail::CatmullRom(integral_, u_lo)) /
          (u_hi - u_lo);
      rows_[b] = x2;
      a00 += x2 * x2;
      r0 += x2 * blk.g2;
      coupling[static_cast<std::size_t>(blk.window)] += x2 * Row(blk);
    }
    double s = a00, t = r0;
    for (std::size_t w = 0; w < coupling.size(); ++w) {
      if (!used_[w]) continue;
      inverse_c_[w] = inverse_[w] * coupling[w];
      s -= coupling[w].dot(inverse_c_[w]);
      t -= coupling[w].dot(solve_y_[w]);
    }
    const double scale_b = t / s;
    if (!std::isfinite(scale_b) || !(scale_b > 0.0)) {
      return std::numeric_limits<double>::infinity();
    }
    for (std::size_t w = 0; w < coupling.size(); ++w) {
      beta_[w] = used_[w] ? Eigen::Vector4d(solve_y_[w] - scale_b * inverse_c_[w])
                          : Eigen::Vector4d::Zero();
    }
    double rss = 0.0;
    if (residuals != nullptr) residuals->resize(blocks_.size());
    for (std::size_t b = 0; b < blocks_.size(); ++b) {
      if (b >= skip_first_ && b < skip_last_) {
        if (residuals != nullptr) (*residuals)[b] = 0.0;
        continue;
      }
      const Block& blk = blocks_[b];
      const double model =
          scale_b * rows_[b] + Row(blk).dot(beta_[static_cast<std::size_t>(blk.window)]);
      const double r = blk.g2 - model;
      rss += r * r;
      if (residuals != nullptr) (*residuals)[b] = r;
    }
    if (scale != nullptr) *scale = scale_b;
    return rss;
  }

 private:
  // A block's row of the window's unknowns (W_n, W_e, W_d, c).
  static Eigen::Vector4d Row(const Block& blk) {
    return {2.0 * blk.gn, 2.0 * blk.ge, 2.0 * blk.gd, -1.0};
  }

  // The windows' blocks of the normal equations over the included blocks, factorised.
  void Prepare() {
    const auto n = static_cast<std::size_t>(windows_);
    std::vector<Eigen::Matrix4d> a(n, Eigen::Matrix4d::Zero());
    std::vector<Eigen::Vector4d> y(n, Eigen::Vector4d::Zero());
    used_.assign(n, false);
    for (std::size_t b = 0; b < blocks_.size(); ++b) {
      if (b >= skip_first_ && b < skip_last_) continue;
      const Block& blk = blocks_[b];
      const auto w = static_cast<std::size_t>(blk.window);
      const Eigen::Vector4d r = Row(blk);
      a[w] += r * r.transpose();
      y[w] += r * blk.g2;
      used_[w] = true;
    }
    inverse_.assign(n, Eigen::Matrix4d::Zero());
    solve_y_.assign(n, Eigen::Vector4d::Zero());
    inverse_c_.assign(n, Eigen::Vector4d::Zero());
    beta_.assign(n, Eigen::Vector4d::Zero());
    for (std::size_t w = 0; w < n; ++w) {
      if (!used_[w]) continue;
      // The block's inverse through its LDLT (the same as solving each right-hand side).
      const Eigen::LDLT<Eigen::Matrix4d> ldlt(a[w]);
      inverse_[w] = ldlt.solve(Eigen::Matrix4d::Identity());
      solve_y_[w] = inverse_[w] * y[w];
    }
  }

  const detail::UniformSignal& x_;
  std::span<const double> t_;
  std::vector<Block> blocks_;
  int windows_;
  double centre_;
  std::size_t skip_first_ = 0, skip_last_ = 0;
  std::vector<double> rows_;
  std::vector<bool> used_;
  std::vector<Eigen::Matrix4d> inverse_;
  std::vector<Eigen::Vector4d> solve_y_, inverse_c_, beta_, coupling_;
  double step_;
  std::vector<double> integral_;  // of x^2, in samples
};

struct Trial {
  Tie* tie;
  double drift;
  bool drift_free;
};

double Objective(unsigned /*n*/, const double* v, double* /*grad*/, void* data) {
  auto* t = static_cast<Trial*>(data);
  const double r = t->tie->Rss(v[0], t->drift_free ? v[1] : t->drift);
  return std::isfinite(r) ? r : 1e300;
}

}  // namespace

Result<AirspeedTieFit> FitAirspeedTie(double t0_s, double dt_s, std::span<const double> x,
                                      std::span<const double> t, std::span<const double> g_n,
                                      std::span<const double> g_e, std::span<const double> g_d,
                                      double initial_offset_s, double width,
                                      std::optional<double> drift, double window_s) {
  if (!(dt_s > 0.0) || t.size() < 100 || g_n.size() != t.size() || g_e.size() != t.size() ||
      g_d.size() != t.size() || !(width > 0.0) || !(window_s >= 10.0) ||
      !std::isfinite(initial_offset_s)) {
    return MakeError(ErrorCode::kInvalidArgument, "airspeed tie: bad arguments");
  }
  const detail::UniformSignal signal(t0_s, dt_s, x);
  if (!signal.Usable()) {
    return MakeError(ErrorCode::kInvalidArgument, "airspeed tie: the probe airspeed is unusable");
  }
  const double step = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  const auto per_block = static_cast<std::size_t>(std::max(1.0, std::round(0.05 / step)));
  // Blocks inside the probe record under every trial offset, with finite G throughout.
  std::vector<Block> blocks;
  double sum_s = 0.0;
  std::size_t samples = 0;
  for (std::size_t first = 0; first + per_block <= t.size(); first += per_block) {
    Block b;
    b.first = first;
    b.count = per_block;
    const double s_lo = t[first] - initial_offset_s - width - 0.05;
    const double s_hi = t[first + per_block - 1] - initial_offset_s + width + 0.05;
    if (s_lo < signal.Start() || s_hi > signal.End() || !signal.Clean(s_lo, s_hi)) continue;
    bool ok = true;
    for (std::size_t i = first; i < first + per_block && ok; ++i) {
      const double n = g_n[i], e = g_e[i], d = g_d[i];
      if (!std::isfinite(n + e + d)) {
        ok = false;
        break;
      }
      b.g2 += n * n + e * e + d * d;
      b.gn += n;
      b.ge += e;
      b.gd += d;
    }
    if (!ok) continue;
    const auto c = static_cast<double>(per_block);
    b.g2 /= c, b.gn /= c, b.ge /= c, b.gd /= c;
    blocks.push_back(b);
    sum_s += t[first] - initial_offset_s;
    samples += per_block;
  }
  if (blocks.size() < 200) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "airspeed tie: too little of the INS record overlaps the probe's");
  }
  // Windows of about window_s (a short last one joins the one before).
  const double start = t[blocks.front().first], end = t[blocks.back().first];
  const int windows = std::max(1, static_cast<int>(std::floor((end - start) / window_s)));
  for (Block& b : blocks) {
    b.window = std::min(windows - 1, static_cast<int>((t[b.first] - start) / window_s));
  }
  const double centre = sum_s / static_cast<double>(blocks.size());
  Tie tie(signal, t, std::move(blocks), windows, centre, step);
  const double d0 = drift.value_or(0.0);
  // Scan and golden section of the offset, then the offset and drift together.
  const double scan = std::clamp(width / 50.0, 0.001, 0.05);
  double best = initial_offset_s, best_rss = std::numeric_limits<double>::infinity();
  for (double d = initial_offset_s - width; d <= initial_offset_s + width + 1e-12; d += scan) {
    const double r = tie.Rss(d, d0);
    if (r < best_rss) {
      best_rss = r;
      best = d;
    }
  }
  if (!std::isfinite(best_rss)) {
    return MakeError(ErrorCode::kNumerical, "airspeed tie: no offset fits the wind triangle");
  }
  best = numeric::BrentMinimum([&](double d) { return tie.Rss(d, d0); }, best - scan, best + scan,
                               1e-5);
  const bool drift_free = !drift;
  double drift_ppm = d0;
  if (drift_free) {
    Trial trial{&tie, d0, true};
    std::vector<double> v{best, 0.0};
    try {
      nlopt::opt opt(nlopt::LN_NELDERMEAD, 2);
      opt.set_lower_bounds({best - scan, -1000.0});
      opt.set_upper_bounds({best + scan, 1000.0});
      opt.set_initial_step({0.002, 10.0});
      opt.set_xtol_abs({1e-5, 0.05});  // 10 us and 0.05 ppm: far below the sigmas
      opt.set_ftol_rel(1e-14);
      opt.set_maxeval(300);
      opt.set_min_objective(Objective, &trial);
      double f = 0.0;
      opt.optimize(v, f);
    } catch (const std::exception&) {
      // Nelder-Mead's roundoff stop: v holds its best point.
    }
    best = v[0];
    drift_ppm = v[1];
  }
  // Uncertainty: the Hessian of the RSS in (offset, drift), sigma^2 from the residuals.
  std::vector<double> residual;
  double scale = 1.0;
  const double rss = tie.Rss(best, drift_ppm, &residual, &scale);
  double lag1 = 0.0, sum2 = 0.0;
  for (std::size_t i = 0; i < residual.size(); ++i) {
    sum2 += residual[i] * residual[i];
    if (i > 0) lag1 += residual[i] * residual[i - 1];
  }
  const double rho = sum2 > 0.0 ? std::clamp(lag1 / sum2, 0.0, 0.98) : 0.0;
  const auto n = static_cast<double>(tie.size());
  const double sigma2 = rss / std::max(1.0, n - tie.parameters() - 2.0) * (1.0 + rho) / (1.0 - rho);
  const double h0 = 1e-3, h1 = 2.0;
  const auto f = [&](double a, double b) { return tie.Rss(best + a, drift_ppm + b); };
  Eigen::Matrix2d hess;
  hess(0, 0) = (f(h0, 0) - 2.0 * rss + f(-h0, 0)) / (h0 * h0);
  if (drift_free) {
    hess(1, 1) = (f(0, h1) - 2.0 * rss + f(0, -h1)) / (h1 * h1);
    hess(0, 1) = hess(1, 0) = (f(h0, h1) - f(h0, -h1) - f(-h0, h1) + f(-h0, -h1)) / (4 * h0 * h1);
  } else {
    hess(1, 1) = 1.0;
    hess(0, 1) = hess(1, 0) = 0.0;
  }
  AirspeedTieFit out;
  const Eigen::Matrix2d cov = 2.0 * sigma2 * hess.inverse();
  // A jackknife over sixteen groups of blocks, offset and drift refitted: the INS velocity's slow
  // errors, gusts and a model that holds only roughly (straight legs give the wind triangle little
  // to separate the wind from the airspeed) show as the groups' disagreement, which the residuals'
  // lag-one correlation does not see.
  double jackknife = 0.0, jackknife_drift = 0.0;
  {
    constexpr std::size_t kGroups = 16;
    const double half = std::max(0.02, 5.0 * std::sqrt(std::max(0.0, cov(0, 0))));
    std::vector<double> offsets, drifts;
    for (std::size_t k = 0; k < kGroups; ++k) {
      tie.Exclude(k * tie.size() / kGroups, (k + 1) * tie.size() / kGroups);
      const auto [o, d] = detail::NewtonRefit([&](double a, double b) { return tie.Rss(a, b); },
                                              best, drift_ppm, drift_free, half);
      offsets.push_back(o);
      drifts.push_back(d);
    }
    tie.Include();
    jackknife = detail::JackknifeStandardError(offsets);
    jackknife_drift = detail::JackknifeStandardError(drifts);
  }
  out.clock.offset_s = best;
  out.clock.drift_ppm = drift_ppm;
  out.clock.centre_s = tie.centre();
  out.clock.offset_sigma_s = hess(0, 0) > 0.0 && cov(0, 0) > 0.0
                                 ? std::max(std::sqrt(cov(0, 0)), jackknife)
                                 : std::numeric_limits<double>::infinity();
  out.clock.drift_sigma_ppm =
      drift_free ? (cov(1, 1) > 0.0 ? std::max(std::sqrt(cov(1, 1)), jackknife_drift)
                                    : std::numeric_limits<double>::infinity())
                 : 0.0;
  out.clock.samples = samples;
  out.residual_rms = std::sqrt(rss / n);
  out.scale = scale;
  out.windows = windows;
  out.evaluations = tie.evaluations;
  return out;
}

}  // namespace probecal::flight
