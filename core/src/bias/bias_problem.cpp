// BiasProblem (bias_problem.hpp): the calibration applied once, then per evaluation a cubic
// shift of the probe's relative velocity, the biased rotation and, on request, its derivatives.
#include "probecal/core/bias/bias_problem.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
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
  p.end_ = hi;

  FlowSolution flow;
  if (auto ok = flight::ComputeProbeFlow(a, calibration, 0.0, flow); !ok) {
    return std::unexpected(ok.error());
  }
  wind::ProbeMounting mounting;
  mounting.roll_deg = config.probe_mounting_deg[0];
  mounting.pitch_deg = config.probe_mounting_deg[1];
  mounting.yaw_deg = config.probe_mounting_deg[2];
  const Eigen::Matrix3d l_ba = wind::ProbeToBody(mounting);
  for (auto& c : p.relative_body_) c.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d b = l_ba * Eigen::Vector3d(flow.u[i], flow.v[i], flow.w[i]);
    for (int c = 0; c < 3; ++c) p.relative_body_[c][i] = b[c];
  }
  // White sensor noise near the Nyquist frequency would make every objective ripple with the
  // fractional part of the shift (a cubic at half a sample passes 0.64 of the noise variance,
  // at a whole sample all of it), pulling dt to half samples. The aircraft's motion lives far
  // below: a [1 2 3 2 1]/9 smoother (zero at fs/3 and fs/2) takes the noise out first.
  std::vector<double> copy;
  for (auto& c : p.relative_body_) {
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
  const std::size_t m = p.size();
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

Status BiasProblem::Evaluate(const BiasParameters& bias, SegmentWind& out, bool jacobian,
                             std::size_t limit) const {
  if (!(bias.zeta > 0.0) || !std::isfinite(bias.delta_t_s)) {
    return MakeError(ErrorCode::kInvalidArgument, "bias: zeta must be > 0 and dt finite");
  }
  const std::size_t m = limit > 0 ? std::min(limit, size()) : size();
  const double shift = bias.delta_t_s * rate_hz_;
  const double first = static_cast<double>(begin_) + shift;
  if (first < 1.0 || static_cast<double>(end_ - 1) + shift + 2.0 >
                         static_cast<double>(relative_body_[0].size() - 1)) {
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
  const auto& rb = relative_body_;
  for (std::size_t j = 0; j < m; ++j) {
    const std::ptrdiff_t s = i0 + static_cast<std::ptrdiff_t>(j);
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
