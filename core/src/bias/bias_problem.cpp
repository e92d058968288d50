// BiasProblem (bias_problem.hpp): the calibration applied once, then per evaluation a cubic
// shift of the probe's relative velocity, the biased rotation and, on request, its derivatives.
#include "probecal/core/bias/bias_problem.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "probecal/core/wind/rotations.hpp"

namespace probecal::bias {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Catmull-Rom weights of samples i-1, i, i+1, i+2 at fraction f of [i, i+1], and their
// derivatives with respect to f.
void CatmullRom(double f, double w[4], double dw[4]) {
  const double f2 = f * f, f3 = f2 * f;
  w[0] = 0.5 * (-f3 + 2.0 * f2 - f);
  w[1] = 0.5 * (3.0 * f3 - 5.0 * f2 + 2.0);
  w[2] = 0.5 * (-3.0 * f3 + 4.0 * f2 + f);
  w[3] = 0.5 * (f3 - f2);
  dw[0] = 0.5 * (-3.0 * f2 + 4.0 * f - 1.0);
  dw[1] = 0.5 * (9.0 * f2 - 10.0 * f);
  dw[2] = 0.5 * (-9.0 * f2 + 8.0 * f + 1.0);
  dw[3] = 0.5 * (3.0 * f2 - 2.0 * f);
}

// L_IB = Rz(psi) Ry(theta) Rx(phi) from cosines and sines, and optionally its three partial
// derivatives.
Eigen::Matrix3d Rotation(double cy, double sy, double cp, double sp, double cr, double sr) {
  Eigen::Matrix3d l;
  l << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return l;
}

}  // namespace

std::array<double, kParameters> ToArray(const BiasParameters& b) {
  return {b.delta_theta_deg, b.delta_phi_deg, b.delta_gamma_deg, b.zeta, b.delta_t_s};
}

BiasParameters FromArray(const std::array<double, kParameters>& x) {
  BiasParameters b;
  b.delta_theta_deg = x[kDeltaTheta];
  b.delta_phi_deg = x[kDeltaPhi];
  b.delta_gamma_deg = x[kDeltaGamma];
  b.zeta = x[kZeta];
  b.delta_t_s = x[kDeltaT];
  return b;
}

Result<BiasProblem> BiasProblem::Build(const flight::FlightConfig& config,
                                       const flight::AlignedFlight& a,
                                       const ProbeCalibration& calibration, std::size_t begin,
                                       std::size_t end, double max_abs_dt_s) {
  const std::size_t n = a.size();
  if (!(max_abs_dt_s >= 0.0 && std::isfinite(max_abs_dt_s))) {
    return MakeError(ErrorCode::kInvalidArgument, "bias: the dt bound must be finite and >= 0");
  }
  if (!(a.output_rate_hz > 0.0) || n < 8) {
    return MakeError(ErrorCode::kInvalidArgument, "bias: the aligned flight is empty");
  }
  BiasProblem p;
  p.rate_hz_ = a.output_rate_hz;
  const auto margin = static_cast<std::size_t>(std::ceil(max_abs_dt_s * p.rate_hz_)) + 3;
  if (end > n) end = n;
  const std::size_t lo = std::max(begin, margin);
  const std::size_t hi = n > margin ? std::min(end, n - margin) : 0;
  if (hi <= lo + 8) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "bias: the segment leaves no samples once a time shift of up to " +
                         std::to_string(max_abs_dt_s) + " s must stay inside the probe record");
  }
  if (lo != begin || hi != end) {
    p.notes_.push_back("segment shrunk by " + std::to_string((lo - begin + end - hi)) +
                       " samples so a shift of up to " + std::to_string(max_abs_dt_s) +
                       " s stays inside the probe record");
  }
  p.begin_ = lo;

  FlowSolution flow;
  if (auto ok = flight::ComputeProbeFlow(a, calibration, 0.0, flow); !ok) {
    return std::unexpected(ok.error());
  }
  wind::ProbeMounting mounting;
  mounting.roll_deg = config.probe_mounting_deg[0];
  mounting.pitch_deg = config.probe_mounting_deg[1];
  mounting.yaw_deg = config.probe_mounting_deg[2];
  const Eigen::Matrix3d l_ba = wind::ProbeToBody(mounting);
  auto relative = std::make_shared<std::array<std::vector<double>, 3>>();
  for (auto& c : *relative) c.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d b = l_ba * Eigen::Vector3d(flow.u[i], flow.v[i], flow.w[i]);
    for (int c = 0; c < 3; ++c) (*relative)[c][i] = b[c];
  }
  // White sensor noise near the Nyquist frequency would make every objective ripple with the
  // fractional part of the shift (a cubic at half a sample passes 0.64 of the noise variance,
  // at a whole sample all of it), pulling dt to half samples. The aircraft's motion lives far
  // below: a [1 2 3 2 1]/9 smoother (zero at fs/3 and fs/2) takes the noise out first.
  std::vector<double> copy;
  for (auto& c : *relative) {
    copy = c;
    for (std::size_t i = 2; i + 2 < n; ++i) {
      c[i] =
          (copy[i - 2] + 2.0 * copy[i - 1] + 3.0 * copy[i] + 2.0 * copy[i + 1] + copy[i + 2]) / 9.0;
    }
  }

  const Eigen::Vector3d r(config.lever_arm_m[0], config.lever_arm_m[1], config.lever_arm_m[2]);
  const bool rates = a.p_rad_s.size() == n && a.q_rad_s.size() == n && a.r_rad_s.size() == n;
  if (!rates && r.norm() > 0.0) {
    return MakeError(ErrorCode::kInvalidArgument, "bias: a lever arm needs the INS body rates");
  }
  p.relative_body_ = std::move(relative);
  const std::size_t m = hi - lo;
  for (auto* v : {&p.vn_, &p.ve_, &p.vd_, &p.time_s_, &p.yaw_deg_, &p.alt_m_}) v->resize(m);
  for (int c = 0; c < 3; ++c) {
    p.cos_[c].resize(m);
    p.sin_[c].resize(m);
    p.lever_[c].resize(m);
  }
  for (std::size_t j = 0; j < m; ++j) {
    const std::size_t i = p.begin_ + j;
    const double angles[3] = {a.yaw_deg[i] * kDeg, a.pitch_deg[i] * kDeg, a.roll_deg[i] * kDeg};
    for (int c = 0; c < 3; ++c) {
      p.cos_[c][j] = std::cos(angles[c]);
      p.sin_[c][j] = std::sin(angles[c]);
    }
    p.vn_[j] = a.vn[i];
    p.ve_[j] = a.ve[i];
    p.vd_[j] = a.vd[i];
    p.time_s_[j] = a.time_s[i];
    p.yaw_deg_[j] = a.yaw_deg[i];
    p.alt_m_[j] = a.alt_m[i];
    const Eigen::Vector3d omega =
        rates ? Eigen::Vector3d(a.p_rad_s[i], a.q_rad_s[i], a.r_rad_s[i]) : Eigen::Vector3d::Zero();
    const Eigen::Vector3d lever = omega.cross(r);
    for (int c = 0; c < 3; ++c) p.lever_[c][j] = lever[c];
  }
  return p;
}

namespace {

// The centred mean of x over `width` samples at index i ([i - width/2, i - width/2 + width)),
// over the finite samples of the window (NaN if none), from prefix sums of values and counts.
class WindowMean {
 public:
  WindowMean(const std::vector<double>& x, std::size_t width) : width_(width) {
    sum_.assign(x.size() + 1, 0.0);
    count_.assign(x.size() + 1, 0);
    for (std::size_t i = 0; i < x.size(); ++i) {
      const bool ok = std::isfinite(x[i]);
      sum_[i + 1] = sum_[i] + (ok ? x[i] : 0.0);
      count_[i + 1] = count_[i] + (ok ? 1 : 0);
    }
  }
  double operator()(std::size_t i) const {
    const std::size_t n = sum_.size() - 1;
    const std::size_t lo = i >= width_ / 2 ? i - width_ / 2 : 0;
    const std::size_t hi = std::min(n, lo + width_);
    const std::size_t c = count_[hi] - count_[lo];
    return c > 0 ? (sum_[hi] - sum_[lo]) / static_cast<double>(c)
                 : std::numeric_limits<double>::quiet_NaN();
  }

 private:
  std::size_t width_;
  std::vector<double> sum_;
  std::vector<std::size_t> count_;
};

}  // namespace

BiasProblem BiasProblem::Subset(std::size_t offset, std::size_t count, std::size_t stride) const {
  BiasProblem p;
  stride = std::max<std::size_t>(1, stride);
  offset = std::min(offset, size() - 1);
  count = std::clamp<std::size_t>(count, 1, size() - offset);
  const std::size_t m = (count + stride - 1) / stride;
  p.begin_ = begin_ + offset * stride_;
  p.stride_ = stride_ * stride;
  p.rate_hz_ = rate_hz_;
  p.notes_ = notes_;
  // Every stride-th sample alone would fold the noise above the new Nyquist frequency into the
  // band (on a 20-minute flight at stride 20 the dt scan's error grew fourfold): each kept
  // sample is the mean of the `stride` samples around it, the probe record's too (before the
  // shift, so a shifted mean is the mean of the shifted samples).
  const auto take = [&](const std::vector<double>& from, std::vector<double>& to, bool mean) {
    to.resize(m);
    if (!mean || stride == 1) {
      for (std::size_t j = 0; j < m; ++j) to[j] = from[offset + j * stride];
      return;
    }
    const WindowMean window(from, stride);
    for (std::size_t j = 0; j < m; ++j) to[j] = window(offset + j * stride);
  };
  for (int c = 0; c < 3; ++c) {
    take(cos_[c], p.cos_[c], true);
    take(sin_[c], p.sin_[c], true);
    take(lever_[c], p.lever_[c], true);
  }
  take(vn_, p.vn_, true);
  take(ve_, p.ve_, true);
  take(vd_, p.vd_, true);
  take(time_s_, p.time_s_, false);
  take(yaw_deg_, p.yaw_deg_, false);
  take(alt_m_, p.alt_m_, false);
  if (stride == 1) {
    p.relative_body_ = relative_body_;
  } else {
    auto smoothed = std::make_shared<std::array<std::vector<double>, 3>>();
    for (int c = 0; c < 3; ++c) {
      const auto& from = (*relative_body_)[c];
      const WindowMean window(from, p.stride_);
      auto& to = (*smoothed)[c];
      to.resize(from.size());
      for (std::size_t i = 0; i < from.size(); ++i) to[i] = window(i);
    }
    p.relative_body_ = std::move(smoothed);
  }
  return p;
}

Status BiasProblem::Evaluate(const BiasParameters& bias, SegmentWind& out, bool jacobian,
                             std::size_t limit) const {
  if (!(bias.zeta > 0.0) || !std::isfinite(bias.delta_t_s)) {
    return MakeError(ErrorCode::kInvalidArgument, "bias: zeta must be > 0 and dt finite");
  }
  const std::size_t m = limit > 0 ? std::min(limit, size()) : size();
  const double shift = bias.delta_t_s * rate_hz_;
  const double first = static_cast<double>(begin_) + shift;
  const auto& rb = *relative_body_;
  if (first < 1.0 ||
      static_cast<double>(end() - 1) + shift + 2.0 > static_cast<double>(rb[0].size() - 1)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "bias: dt " + std::to_string(bias.delta_t_s) +
                         " s moves the segment outside the probe record");
  }
  out.east.resize(m);
  out.north.resize(m);
  out.up.resize(m);
  out.has_jacobian = jacobian;
  if (jacobian) {
    for (int k = 0; k < kParameters; ++k) {
      out.d_east[k].resize(m);
      out.d_north[k].resize(m);
      out.d_up[k].resize(m);
    }
  }
  const double k = std::sqrt(bias.zeta);
  const double d_angle[3] = {bias.delta_gamma_deg * kDeg, bias.delta_theta_deg * kDeg,
                             bias.delta_phi_deg * kDeg};
  double cd[3], sd[3];
  for (int c = 0; c < 3; ++c) {
    cd[c] = std::cos(d_angle[c]);
    sd[c] = std::sin(d_angle[c]);
  }
  // The shift is the same for every sample: one set of weights.
  const double base = std::floor(first);
  double w[4], dw[4];
  CatmullRom(first - base, w, dw);
  const auto i0 = static_cast<std::ptrdiff_t>(base) - 1;
  const auto step = static_cast<std::ptrdiff_t>(stride_);
  for (std::size_t j = 0; j < m; ++j) {
    const std::ptrdiff_t s = i0 + static_cast<std::ptrdiff_t>(j) * step;
    Eigen::Vector3d rel, d_rel;
    for (int c = 0; c < 3; ++c) {
      const double* x = rb[c].data() + s;
      rel[c] = w[0] * x[0] + w[1] * x[1] + w[2] * x[2] + w[3] * x[3];
      d_rel[c] = (dw[0] * x[0] + dw[1] * x[1] + dw[2] * x[2] + dw[3] * x[3]) * rate_hz_;
    }
    const Eigen::Vector3d body =
        Eigen::Vector3d(lever_[0][j], lever_[1][j], lever_[2][j]) - k * rel;
    // cos(a + d), sin(a + d) of yaw, pitch, roll.
    double c[3], sn[3];
    for (int a = 0; a < 3; ++a) {
      c[a] = cos_[a][j] * cd[a] - sin_[a][j] * sd[a];
      sn[a] = sin_[a][j] * cd[a] + cos_[a][j] * sd[a];
    }
    const Eigen::Matrix3d l = Rotation(c[0], sn[0], c[1], sn[1], c[2], sn[2]);
    const Eigen::Vector3d ned = l * body;
    out.north[j] = vn_[j] + ned[0];
    out.east[j] = ve_[j] + ned[1];
    out.up[j] = -(vd_[j] + ned[2]);
    if (!jacobian) continue;
    // Partial derivatives of L with respect to yaw, pitch and roll (per radian).
    Eigen::Matrix3d dy, dp, dr;
    dy << -sn[0] * c[1], -sn[0] * sn[1] * sn[2] - c[0] * c[2], -sn[0] * sn[1] * c[2] + c[0] * sn[2],
        c[0] * c[1], c[0] * sn[1] * sn[2] - sn[0] * c[2], c[0] * sn[1] * c[2] + sn[0] * sn[2],  //
        0.0, 0.0, 0.0;
    dp << -c[0] * sn[1], c[0] * c[1] * sn[2], c[0] * c[1] * c[2],   //
        -sn[0] * sn[1], sn[0] * c[1] * sn[2], sn[0] * c[1] * c[2],  //
        -c[1], -sn[1] * sn[2], -sn[1] * c[2];
    dr << 0.0, c[0] * sn[1] * c[2] + sn[0] * sn[2], -c[0] * sn[1] * sn[2] + sn[0] * c[2],  //
        0.0, sn[0] * sn[1] * c[2] - c[0] * sn[2], -sn[0] * sn[1] * sn[2] - c[0] * c[2],    //
        0.0, c[1] * c[2], -c[1] * sn[2];
    const Eigen::Vector3d d[kParameters] = {dp * body * kDeg, dr * body * kDeg, dy * body * kDeg,
                                            l * (-0.5 / k * rel), l * (-k * d_rel)};
    for (int q = 0; q < kParameters; ++q) {
      out.d_north[q][j] = d[q][0];
      out.d_east[q][j] = d[q][1];
      out.d_up[q][j] = -d[q][2];
    }
  }
  return {};
}

}  // namespace probecal::bias
