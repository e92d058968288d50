// Reference comparison, altitude profiles and the Monte Carlo wind uncertainty (comparison.hpp).
#include "probecal/core/bias/comparison.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "../sim/random.hpp"

namespace probecal::bias {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Where the wind (east, north) comes from, deg in [0, 360).
double FromDirection(double east, double north) {
  const double d = std::atan2(-east, -north) / kDeg;
  return d < 0.0 ? d + 360.0 : d;
}

double Wrap180(double d) {
  d = std::fmod(d + 180.0, 360.0);
  if (d < 0.0) d += 360.0;
  return d - 180.0;
}

PairedStatistics Paired(const std::vector<double>& a, const std::vector<double>& r) {
  PairedStatistics s;
  const auto n = static_cast<double>(a.size());
  s.pairs = a.size();
  double ma = 0.0, mr = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ma += a[i];
    mr += r[i];
  }
  ma /= n;
  mr /= n;
  double saa = 0.0, srr = 0.0, sar = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    saa += (a[i] - ma) * (a[i] - ma);
    srr += (r[i] - mr) * (r[i] - mr);
    sar += (a[i] - ma) * (r[i] - mr);
  }
  s.mean_difference = ma - mr;
  s.sd_aircraft = std::sqrt(saa / (n - 1.0));
  s.sd_reference = std::sqrt(srr / (n - 1.0));
  s.sd_difference = std::sqrt(std::max(0.0, saa + srr - 2.0 * sar) / (n - 1.0));
  s.correlation = saa > 0.0 && srr > 0.0 ? sar / std::sqrt(saa * srr) : 0.0;
  s.band_low = s.mean_difference - 2.0 * s.sd_difference;
  s.band_high = s.mean_difference + 2.0 * s.sd_difference;
  return s;
}

}  // namespace

Result<ReferenceComparison> CompareWithReference(const flight::WindSeries& wind,
                                                 const flight::SonicSeries& reference,
                                                 double average_s, double max_gap_s) {
  if (!(average_s >= 0.0) || !(max_gap_s > 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "reference comparison: average_s >= 0 and max_gap_s > 0");
  }
  const auto& t = wind.time_unix_s;
  // Pairs of (aircraft, reference) wind vectors at the reference's times.
  std::vector<double> time, ae, an, re, rn;
  for (std::size_t k = 0; k < reference.size(); ++k) {
    const double tk = reference.time_unix_s[k];
    if (t.size() < 2 || !(tk >= t.front() && tk < t.back())) continue;
    const auto it = std::upper_bound(t.begin(), t.end(), tk);
    const auto j = static_cast<std::size_t>(it - t.begin());
    const std::size_t i = j - 1;
    if (t[j] - t[i] > max_gap_s) continue;
    const double f = (tk - t[i]) / (t[j] - t[i]);
    const double e = wind.eastward[i] + f * (wind.eastward[j] - wind.eastward[i]);
    const double n = wind.northward[i] + f * (wind.northward[j] - wind.northward[i]);
    if (!std::isfinite(e + n + reference.u[k] + reference.v[k])) continue;
    time.push_back(tk);
    ae.push_back(e);
    an.push_back(n);
    re.push_back(reference.u[k]);
    rn.push_back(reference.v[k]);
  }
  if (average_s > 0.0 && !time.empty()) {  // vector means over blocks of average_s
    std::vector<double> be, bn, ce, cn;
    std::size_t start = 0;
    for (std::size_t i = 1; i <= time.size(); ++i) {
      if (i < time.size() && time[i] - time[start] < average_s) continue;
      const auto count = static_cast<double>(i - start);
      double s[4] = {};
      for (std::size_t q = start; q < i; ++q) {
        s[0] += ae[q];
        s[1] += an[q];
        s[2] += re[q];
        s[3] += rn[q];
      }
      // A block cut short by a gap or the end is left out unless it covers most of average_s.
      if (time[i - 1] - time[start] >= 0.8 * average_s || i - start == time.size()) {
        be.push_back(s[0] / count);
        bn.push_back(s[1] / count);
        ce.push_back(s[2] / count);
        cn.push_back(s[3] / count);
      }
      start = i;
    }
    ae = std::move(be);
    an = std::move(bn);
    re = std::move(ce);
    rn = std::move(cn);
  }
  if (ae.size() < 3) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "reference comparison: only " + std::to_string(ae.size()) +
                         " aircraft/reference pairs overlap in time (want >= 3)");
  }
  ReferenceComparison out;
  out.average_s = average_s;
  std::vector<double> sa(ae.size()), sr(ae.size()), da(ae.size()), dr(ae.size());
  double me = 0.0, mn = 0.0;
  for (std::size_t i = 0; i < ae.size(); ++i) {
    me += re[i];
    mn += rn[i];
  }
  const double mean_direction = FromDirection(me, mn);
  for (std::size_t i = 0; i < ae.size(); ++i) {
    sa[i] = std::hypot(ae[i], an[i]);
    sr[i] = std::hypot(re[i], rn[i]);
    da[i] = mean_direction + Wrap180(FromDirection(ae[i], an[i]) - mean_direction);
    dr[i] = mean_direction + Wrap180(FromDirection(re[i], rn[i]) - mean_direction);
  }
  out.speed = Paired(sa, sr);
  out.direction = Paired(da, dr);
  return out;
}

Result<std::vector<ProfileBin>> AltitudeProfile(const flight::WindSeries& wind, double bin_m,
                                                std::size_t min_samples) {
  if (!(bin_m > 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "altitude profile: bin_m must be > 0");
  }
  struct Sum {
    std::size_t n = 0;
    double speed = 0.0, speed2 = 0.0, east = 0.0, north = 0.0;
  };
  std::vector<std::pair<long, Sum>> bins;  // sorted by bin index
  for (std::size_t i = 0; i < wind.size(); ++i) {
    const double e = wind.eastward[i], n = wind.northward[i], z = wind.altitude_m[i];
    if (!std::isfinite(e + n + z)) continue;
    const long key = std::lround(std::floor(z / bin_m));
    auto it = std::lower_bound(bins.begin(), bins.end(), key,
                               [](const auto& b, long k) { return b.first < k; });
    if (it == bins.end() || it->first != key) it = bins.insert(it, {key, Sum{}});
    Sum& s = it->second;
    const double speed = std::hypot(e, n);
    ++s.n;
    s.speed += speed;
    s.speed2 += speed * speed;
    s.east += e;
    s.north += n;
  }
  std::vector<ProfileBin> out;
  for (const auto& [key, s] : bins) {
    if (s.n < std::max<std::size_t>(2, min_samples)) continue;
    ProfileBin b;
    const auto n = static_cast<double>(s.n);
    b.altitude_m = (static_cast<double>(key) + 0.5) * bin_m;
    b.samples = s.n;
    b.speed_mps = s.speed / n;
    b.speed_sd_mps = std::sqrt(std::max(0.0, (s.speed2 - n * b.speed_mps * b.speed_mps) / (n - 1)));
    b.from_direction_deg = FromDirection(s.east / n, s.north / n);
    out.push_back(b);
  }
  if (out.empty()) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "altitude profile: no bin of " + std::to_string(bin_m) + " m holds " +
                         std::to_string(min_samples) + " valid samples");
  }
  return out;
}

Status WindUncertaintyOptions::Validate() const {
  const auto bad = [](const char* what) {
    return MakeError(ErrorCode::kInvalidArgument, std::string("wind uncertainty: ") + what);
  };
  if (draws < 10 || draws > 100000) return bad("draws in 10..100000");
  for (double v : {heading_deg, pitch_roll_deg, velocity_mps, flow_angle_deg, q_fraction}) {
    if (!(v >= 0.0 && std::isfinite(v))) return bad("every accuracy must be finite and >= 0");
  }
  if (q_fraction >= 0.5) return bad("q_fraction < 0.5");
  return {};
}

Result<WindUncertainty> MonteCarloWindUncertainty(const flight::FlightConfig& config,
                                                  const flight::AlignedFlight& aligned,
                                                  const ProbeCalibration& calibration,
                                                  const BiasParameters& estimate,
                                                  const std::array<double, kParameters>& u,
                                                  const WindUncertaintyOptions& o,
                                                  const ProgressCallback& progress) {
  if (auto ok = o.Validate(); !ok) return std::unexpected(ok.error());
  const auto known = [](double v) { return std::isfinite(v) ? v : 0.0; };
  const double s_theta = std::hypot(o.pitch_roll_deg, o.flow_angle_deg, known(u[kDeltaTheta]));
  const double s_phi = std::hypot(o.pitch_roll_deg, known(u[kDeltaPhi]));
  const double s_gamma = std::hypot(o.heading_deg, o.flow_angle_deg, known(u[kDeltaGamma]));
  const double s_zeta = std::hypot(o.q_fraction * estimate.zeta, known(u[kZeta]));
  const double s_dt = known(u[kDeltaT]);
  sim::detail::Rng rng(o.seed, 0xB1A5);
  const std::size_t n = aligned.size();
  // Welford's running mean and sum of squares per sample and component.
  std::array<std::vector<double>, 3> mean, m2;
  for (int c = 0; c < 3; ++c) {
    mean[c].assign(n, 0.0);
    m2[c].assign(n, 0.0);
  }
  for (int d = 0; d < o.draws; ++d) {
    if (!ReportProgress(progress, static_cast<double>(d) / o.draws, "wind uncertainty")) {
      return MakeError(ErrorCode::kCancelled, "wind uncertainty cancelled");
    }
    BiasParameters b = estimate;
    b.delta_theta_deg += rng.Gauss(s_theta);
    b.delta_phi_deg += rng.Gauss(s_phi);
    b.delta_gamma_deg += rng.Gauss(s_gamma);
    b.zeta = std::max(0.5 * estimate.zeta, b.zeta + rng.Gauss(s_zeta));
    b.delta_t_s += rng.Gauss(s_dt);
    const double dv[3] = {rng.Gauss(o.velocity_mps), rng.Gauss(o.velocity_mps),
                          rng.Gauss(o.velocity_mps)};
    auto wind = flight::ComputeFlightWind(config, aligned, calibration, b);
    if (!wind) return std::unexpected(wind.error());
    const auto& w = wind->wind;
    const std::vector<double>* comp[3] = {&w.eastward, &w.northward, &w.upward};
    const double k = d + 1.0;
    for (int c = 0; c < 3; ++c) {
      for (std::size_t i = 0; i < n; ++i) {
        const double x = (*comp[c])[i] + dv[c];
        const double delta = x - mean[c][i];
        mean[c][i] += delta / k;
        m2[c][i] += delta * (x - mean[c][i]);
      }
    }
  }
  WindUncertainty out;
  out.draws = o.draws;
  std::vector<double>* sd[3] = {&out.east, &out.north, &out.up};
  double* median[3] = {&out.median_east, &out.median_north, &out.median_up};
  for (int c = 0; c < 3; ++c) {
    sd[c]->resize(n);
    std::vector<double> valid;
    for (std::size_t i = 0; i < n; ++i) {
      (*sd[c])[i] = std::sqrt(m2[c][i] / (o.draws - 1));  // NaN stays NaN
      if (std::isfinite((*sd[c])[i])) valid.push_back((*sd[c])[i]);
    }
    if (valid.empty()) {
      return MakeError(ErrorCode::kInvalidArgument, "wind uncertainty: no valid wind sample");
    }
    std::nth_element(valid.begin(), valid.begin() + valid.size() / 2, valid.end());
    *median[c] = valid[valid.size() / 2];
  }
  ReportProgress(progress, 1.0, "wind uncertainty done");
  return out;
}

}  // namespace probecal::bias
