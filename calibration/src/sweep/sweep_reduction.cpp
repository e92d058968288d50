// Reduction of raw point samples to statistics; see sweep_reduction.hpp.
#include "probecal/calibration/sweep_reduction.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "probecal/core/atmosphere.hpp"
#include "probecal/core/statistics.hpp"

namespace probecal::calibration {
namespace {

using traverse::ChannelRole;

constexpr int Role(ChannelRole r) { return static_cast<int>(r); }

const std::vector<double>* SeriesOf(const traverse::RigSamples& s, int role) {
  if (role < 5) return &s.hole_pa[static_cast<std::size_t>(role)];
  if (role == Role(ChannelRole::kTotal)) return &s.total_pa;
  if (role == Role(ChannelRole::kStatic)) return &s.static_pa;
  if (role == Role(ChannelRole::kDynamic)) return &s.dynamic_pa;
  return nullptr;  // supply: used inside the conversion only
}

double Mean(std::span<const double> x) {
  double sum = 0.0;
  for (double v : x) sum += v;
  return x.empty() ? kNaN : sum / static_cast<double>(x.size());
}

}  // namespace

std::size_t RawSamples::frames() const {
  std::size_t n = 0;
  for (const auto& v : pa) n = std::max(n, v.size());
  return n;
}

double EffectiveSampleSize(std::span<const double> x) {
  const std::size_t n = x.size();
  if (n < 4) return static_cast<double>(n);
  const double mean = Mean(x);
  double c0 = 0.0;
  for (double v : x) c0 += (v - mean) * (v - mean);
  if (!(c0 > 0.0)) return static_cast<double>(n);
  auto rho = [&](std::size_t k) {
    double c = 0.0;
    for (std::size_t i = 0; i + k < n; ++i) c += (x[i] - mean) * (x[i + k] - mean);
    return c / c0;
  };
  // Geyer: sum pairs Gamma_m = rho(2m) + rho(2m+1) while positive.
  double tau = -1.0;
  for (std::size_t m = 0; 2 * m + 1 < n / 2; ++m) {
    const double gamma = (m == 0 ? 1.0 : rho(2 * m)) + rho(2 * m + 1);
    if (gamma <= 0.0) break;
    tau += 2.0 * gamma;
  }
  tau = std::max(tau, 1.0);
  return static_cast<double>(n) / tau;
}

ChannelStatistics SeriesStatistics(std::span<const double> x, double mad_threshold) {
  ChannelStatistics s;
  if (x.empty()) return s;
  const double median = stats::Median(x);
  std::vector<double> dev(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) dev[i] = std::abs(x[i] - median);
  const double mad = stats::Median(dev);
  const double limit = mad_threshold * 1.4826 * mad;
  std::vector<double> kept;
  kept.reserve(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (mad > 0.0 && dev[i] > limit) continue;
    kept.push_back(x[i]);
  }
  s.n = static_cast<int>(kept.size());
  s.rejected = static_cast<int>(x.size() - kept.size());
  s.mean = Mean(kept);
  if (kept.size() >= 2) {
    double m2 = 0.0;
    for (double v : kept) m2 += (v - s.mean) * (v - s.mean);
    s.std = std::sqrt(m2 / static_cast<double>(kept.size() - 1));
    s.sem = s.std / std::sqrt(EffectiveSampleSize(kept));
  }
  return s;
}

RawSamples SeriesByRole(const traverse::RigSamples& samples, double rate_hz,
                        const ZeroReading* zero) {
  RawSamples raw;
  raw.rate_hz = rate_hz;
  raw.first_frame = samples.frame_index.empty() ? 0 : samples.frame_index.front();
  for (int r = 0; r < traverse::kChannelRoleCount; ++r) {
    const std::vector<double>* s = SeriesOf(samples, r);
    if (s == nullptr || s->empty()) continue;
    double offset = 0.0;
    if (zero != nullptr && zero->offsets[static_cast<std::size_t>(r)].n > 0) {
      offset = zero->offsets[static_cast<std::size_t>(r)].mean;
    }
    auto& out = raw.pa[static_cast<std::size_t>(r)];
    out.reserve(s->size());
    for (double v : *s) out.push_back(v - offset);
  }
  return raw;
}

void ReduceInto(const RawSamples& raw, const traverse::AmbientSection& ambient,
                const ReductionOptions& options, SweepPoint& point) {
  for (int r = 0; r < traverse::kChannelRoleCount; ++r) {
    point.channels[static_cast<std::size_t>(r)] =
        SeriesStatistics(raw.pa[static_cast<std::size_t>(r)], options.mad_threshold);
  }
  TunnelState& t = point.tunnel;
  t.dynamic_pa = point.channels[Role(ChannelRole::kDynamic)].mean;
  const auto& st = point.channels[Role(ChannelRole::kStatic)];
  t.static_abs_pa = ambient.pressure_pa + (st.n > 0 ? st.mean : 0.0);
  t.temperature_k = ambient.temperature_k;
  t.relative_humidity = ambient.relative_humidity_pct / 100.0;
  t.density_kg_m3 =
      atmosphere::MoistAirDensity(t.static_abs_pa, t.temperature_k, ambient.relative_humidity_pct);
  if (t.dynamic_pa > 0.0) {
    t.speed_m_s =
        atmosphere::AirspeedFromDynamicPressure(t.dynamic_pa, t.static_abs_pa, t.density_kg_m3);
    t.mach = atmosphere::MachFromDynamicPressure(t.dynamic_pa, t.static_abs_pa);
    if (options.probe_diameter_m > 0.0) {
      t.reynolds = atmosphere::ReynoldsNumber(t.density_kg_m3, t.speed_m_s,
                                              options.probe_diameter_m, t.temperature_k);
    }
  }
}

CoefficientErrors CoefficientStandardErrors(const RawSamples& raw,
                                            const ReductionOptions& options) {
  CoefficientErrors e;
  const PortMap& m = options.ports;
  const auto& c = raw.pa[static_cast<std::size_t>(m.centre - 1)];
  const auto& rt = raw.pa[static_cast<std::size_t>(m.right - 1)];
  const auto& lf = raw.pa[static_cast<std::size_t>(m.left - 1)];
  const auto& dn = raw.pa[static_cast<std::size_t>(m.down - 1)];
  const auto& up = raw.pa[static_cast<std::size_t>(m.up - 1)];
  const std::size_t n = std::min({c.size(), rt.size(), lf.size(), dn.size(), up.size()});
  if (n < 4) return e;
  std::vector<double> yaw(n), pitch(n);
  for (std::size_t i = 0; i < n; ++i) {
    const ProbeCoefficients k =
        ComputeCoefficients(options.coefficients, HolePressures{c[i], rt[i], lf[i], dn[i], up[i]});
    yaw[i] = k.cp_yaw;
    pitch[i] = k.cp_pitch;
  }
  const ChannelStatistics sy = SeriesStatistics(yaw, options.mad_threshold);
  const ChannelStatistics sp = SeriesStatistics(pitch, options.mad_threshold);
  e.cp_yaw = sy.mean;
  e.cp_pitch = sp.mean;
  e.cp_yaw_sem = sy.sem;
  e.cp_pitch_sem = sp.sem;
  return e;
}

ZeroReading ZeroFromSamples(const traverse::RigSamples& samples, double rate_hz,
                            ZeroReading::When when, double mad_threshold) {
  ZeroReading z;
  z.when = when;
  const RawSamples raw = SeriesByRole(samples, rate_hz, nullptr);
  for (int r = 0; r < traverse::kChannelRoleCount; ++r) {
    z.offsets[static_cast<std::size_t>(r)] =
        SeriesStatistics(raw.pa[static_cast<std::size_t>(r)], mad_threshold);
  }
  return z;
}

}  // namespace probecal::calibration
