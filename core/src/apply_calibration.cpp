#include "probecal/core/apply_calibration.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "probecal/core/atmosphere.hpp"
#include "probecal/core/units.hpp"
#include "speed_evaluator.hpp"

namespace probecal {
namespace {

// Samples go through in blocks of kBlock, one stage at a time over the whole block (coefficients,
// surfaces, pressures, speed and angles, flags): the arithmetic stages become loops over samples
// that the compiler vectorises, and the library calls of one stage overlap. Outputs are written
// once, block by block.
using detail::kBlock;
using detail::SpeedEvaluator;
using detail::SurfaceValues;

Status CheckLengths(const PressureSeries& p) {
  const std::size_t n = p.size();
  for (auto s : {p.right, p.left, p.down, p.up}) {
    if (s.size() != n) {
      return MakeError(ErrorCode::kInvalidArgument, "apply: hole pressure arrays differ in length");
    }
  }
  for (auto s : {p.reference_pressure, p.temperature_k, p.relative_humidity}) {
    if (!s.empty() && s.size() != n) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "apply: ambient arrays must be empty or as long as the pressures");
    }
  }
  return {};
}

// One ambient quantity: the per-sample column if given, else the override, else the fallback.
struct AmbientColumn {
  std::span<const double> column;
  double constant;

  AmbientColumn(std::span<const double> c, const std::optional<double>& override_, double fallback)
      : column(c), constant(override_ ? *override_ : fallback) {}
  void Fill(std::size_t start, std::size_t m, double* out) const {
    if (column.empty()) {
      std::fill(out, out + m, constant);
    } else {
      std::copy(column.begin() + start, column.begin() + start + m, out);
    }
  }
};

// Quantity of `variable` for a sample with dynamic pressure q and absolute static pressure p.
double SampleSpeedValue(SpeedVariable variable, double q, double p_abs, double rho, double t_k,
                        double diameter_m) {
  switch (variable) {
    case SpeedVariable::kDynamicPressure:
      return q;
    case SpeedVariable::kReynolds: {
      const double u = atmosphere::AirspeedFromDynamicPressure(q, p_abs, rho);
      return atmosphere::ReynoldsNumber(rho, u, diameter_m, t_k);
    }
    case SpeedVariable::kMach:
      break;
  }
  return atmosphere::MachFromDynamicPressure(q, p_abs);
}

// Working arrays of one block (structure of arrays), outputs included.
struct Block {
  std::size_t m = 0;
  HolePressures hp[kBlock];
  ProbeCoefficients c[kBlock];
  bool valid[kBlock];
  double cp_yaw[kBlock], cp_pitch[kBlock];
  double reference[kBlock], temperature[kBlock], humidity[kBlock], vapour[kBlock];
  std::vector<SurfaceValues> per_speed;  // surfaces of each blockwise speed
  SurfaceValues surf;                    // alpha, beta, Cp_total, Cp_static of the sample
  double p_abs[kBlock], rho[kBlock], ta[kBlock], tb[kBlock];
  double total[kBlock], static_[kBlock], q[kBlock], static_abs[kBlock], speed[kBlock];
  double u[kBlock], v[kBlock], w[kBlock];
  std::uint32_t flags[kBlock];

  void AppendTo(FlowSolution& out) const {
    auto append = [this](auto& to, const auto* from) { to.insert(to.end(), from, from + m); };
    append(out.alpha_deg, surf[0].data());
    append(out.beta_deg, surf[1].data());
    append(out.total_pressure, total);
    append(out.static_pressure, static_);
    append(out.dynamic_pressure, q);
    append(out.static_pressure_abs, static_abs);
    append(out.speed, speed);
    append(out.u, u);
    append(out.v, v);
    append(out.w, w);
    append(out.flags, flags);
  }
};

// What one ApplyCalibration call keeps fixed over all samples, and the stages of a block.
class Applier {
 public:
  Applier(const ProbeCalibration& cal, const PressureSeries& p, const AmbientOverrides& ambient)
      : cal_(cal),
        p_(p),
        ref_(cal.speeds[cal.speeds.size() / 2].conditions),
        reference_(p.reference_pressure, ambient.reference_pressure_pa, kNotAvailable),
        temperature_(p.temperature_k, ambient.temperature_k, ref_.temperature_k),
        humidity_(p.relative_humidity, ambient.relative_humidity_pct, ref_.relative_humidity_pct),
        diameter_(cal.probe.tip.diameter_m.value_or(kNotAvailable)) {
    double widest = 0.0;
    for (const auto& s : cal.speeds) {
      evaluators_.emplace_back(s);
      speed_values_.push_back(cal.SpeedValue(s.conditions));
      widest = std::max(widest, s.max_cone_deg);
    }
    cone_limit_ = widest + cal.cone_margin_deg;
    // The cone test compares tan^2 of the cone angle with tan^2 of the limit, and takes the atan
    // only within a hair of it (the same verdict as the atan alone, without an atan per sample).
    const double t = std::tan(units::DegToRad(cone_limit_));
    fast_cone_ = cone_limit_ < 80.0;
    cone_tan2_lo_ = t * t * (1.0 - 1e-9);
    cone_tan2_hi_ = t * t * (1.0 + 1e-9);
    vapour_constant_ = temperature_.column.empty() && humidity_.column.empty();
    vapour_ = atmosphere::VapourPressure(temperature_.constant, humidity_.constant);
  }

  void Run(std::size_t start, Block& blk) const {
    Load(start, blk);
    Surfaces(blk);
    Outputs(blk);
  }

 private:
  // Hole pressures, coefficients and ambient conditions of samples start .. start + m.
  void Load(std::size_t start, Block& blk) const {
    const std::size_t m = blk.m;
    // All gathered before ComputeCoefficients reads them: no stall on store forwarding.
    for (std::size_t b = 0; b < m; ++b) {
      const std::size_t i = start + b;
      blk.hp[b] = HolePressures{p_.centre[i], p_.right[i], p_.left[i], p_.down[i], p_.up[i]};
    }
    for (std::size_t b = 0; b < m; ++b) {
      const ProbeCoefficients& c = blk.c[b] = ComputeCoefficients(cal_.coefficients, blk.hp[b]);
      blk.valid[b] = c.denominator > 0.0 && std::isfinite(c.cp_yaw) && std::isfinite(c.cp_pitch) &&
                     std::isfinite(blk.hp[b].centre);
      blk.cp_yaw[b] = blk.valid[b] ? c.cp_yaw : 0.0;
      blk.cp_pitch[b] = blk.valid[b] ? c.cp_pitch : 0.0;
      blk.flags[b] = blk.valid[b] ? 0U : kFlagInvalid;
    }
    reference_.Fill(start, m, blk.reference);
    temperature_.Fill(start, m, blk.temperature);
    humidity_.Fill(start, m, blk.humidity);
    for (std::size_t b = 0; b < m; ++b) {
      blk.vapour[b] = vapour_constant_
                          ? vapour_
                          : atmosphere::VapourPressure(blk.temperature[b], blk.humidity[b]);
    }
  }

  // Pressures and density (atmosphere::MoistAirDensity, with its vapour pressure computed once
  // per T and RH) of sample b from its Cp_total and Cp_static.
  void Pressures(Block& blk, std::size_t b, double cp_total, double cp_static) const {
    const TotalStatic ts = ReconstructTotalStatic(blk.c[b], blk.hp[b].centre, cp_total, cp_static);
    blk.total[b] = ts.total;
    blk.static_[b] = ts.static_;
    blk.q[b] = ts.total - ts.static_;
    blk.p_abs[b] =
        std::isfinite(blk.reference[b]) ? blk.reference[b] + ts.static_ : ref_.static_pressure_pa;
    const double t = blk.temperature[b], e = blk.vapour[b];
    blk.rho[b] = (blk.p_abs[b] - e) / (atmosphere::kGasConstantDryAir * t) +
                 e / (atmosphere::kGasConstantWaterVapour * t);
  }

  // Surface values of speed k at sample b.
  void SpeedSurfaces(const Block& blk, std::size_t k, std::size_t b, double* out) const {
    if (!evaluators_[k].Blockwise()) {
      evaluators_[k].Evaluate(blk.cp_yaw[b], blk.cp_pitch[b], out);
      return;
    }
    for (int j = 0; j < kSurfaceOutputCount; ++j) out[j] = blk.per_speed[k][j][b];
  }

  // blk.surf for every valid sample (one speed, or interpolated between speeds).
  void Surfaces(Block& blk) const {
    const std::size_t m = blk.m;
    if (evaluators_.size() == 1 && evaluators_[0].Blockwise()) {
      evaluators_[0].EvaluateBlock(blk.cp_yaw, blk.cp_pitch, m, blk.surf);
      return;
    }
    blk.per_speed.resize(evaluators_.size());
    for (std::size_t k = 0; k < evaluators_.size(); ++k) {
      if (evaluators_[k].Blockwise()) {
        evaluators_[k].EvaluateBlock(blk.cp_yaw, blk.cp_pitch, m, blk.per_speed[k]);
      }
    }
    for (std::size_t b = 0; b < m; ++b) {
      if (!blk.valid[b]) continue;
      double values[kSurfaceOutputCount];
      if (evaluators_.size() == 1) {
        SpeedSurfaces(blk, 0, b, values);
      } else {
        blk.flags[b] |= InterpolateSpeeds(blk, b, values);
      }
      for (int j = 0; j < kSurfaceOutputCount; ++j) blk.surf[j][b] = values[j];
    }
  }

  // Fixed point in the speed variable: interpolate between the bracketing speeds, recompute the
  // sample's own speed from the interpolated q, repeat until it settles.
  std::uint32_t InterpolateSpeeds(Block& blk, std::size_t b, double* surf) const {
    const std::size_t n_speeds = evaluators_.size();
    auto speed_value = [&] {
      return SampleSpeedValue(cal_.speed_variable, blk.q[b], blk.p_abs[b], blk.rho[b],
                              blk.temperature[b], diameter_);
    };
    SpeedSurfaces(blk, n_speeds / 2, b, surf);
    Pressures(blk, b, surf[2], surf[3]);
    double s = speed_value();
    double lo_vals[kSurfaceOutputCount], hi_vals[kSurfaceOutputCount];
    std::size_t cached_lo = n_speeds, cached_hi = n_speeds;
    for (int iter = 0; iter < 8 && std::isfinite(s); ++iter) {
      std::size_t k = 0;
      while (k + 2 < n_speeds && s > speed_values_[k + 1]) ++k;
      const double t =
          std::clamp((s - speed_values_[k]) / (speed_values_[k + 1] - speed_values_[k]), 0.0, 1.0);
      if (cached_lo != k) SpeedSurfaces(blk, k, b, lo_vals);
      if (cached_hi != k + 1) SpeedSurfaces(blk, k + 1, b, hi_vals);
      cached_lo = k;
      cached_hi = k + 1;
      for (int j = 0; j < kSurfaceOutputCount; ++j) {
        surf[j] = (1.0 - t) * lo_vals[j] + t * hi_vals[j];
      }
      Pressures(blk, b, surf[2], surf[3]);
      const double s_new = speed_value();
      const bool settled = std::abs(s_new - s) <= 1e-10 * std::abs(s);
      s = s_new;
      if (settled) break;
    }
    const double span = speed_values_.back() - speed_values_.front();
    if (!(s >= speed_values_.front() - 0.02 * span && s <= speed_values_.back() + 0.02 * span)) {
      return kFlagOutsideSpeed;
    }
    return 0;
  }

  [[nodiscard]] bool OutsideCone(double ta, double tb) const {
    const double r2 = ta * ta + tb * tb;
    if (fast_cone_ && r2 > cone_tan2_hi_) return true;
    if (fast_cone_ && r2 < cone_tan2_lo_) return false;
    return units::RadToDeg(std::atan(std::sqrt(r2))) > cone_limit_;
  }

  // Pressures, speed, velocity components and flags from the surface values.
  void Outputs(Block& blk) const {
    const std::size_t m = blk.m;
    for (std::size_t b = 0; b < m; ++b) Pressures(blk, b, blk.surf[2][b], blk.surf[3][b]);
    for (std::size_t b = 0; b < m; ++b) {
      blk.speed[b] = atmosphere::AirspeedFromDynamicPressure(blk.q[b], blk.p_abs[b], blk.rho[b]);
      blk.ta[b] = std::tan(units::DegToRad(blk.surf[0][b]));
      blk.tb[b] = std::tan(units::DegToRad(blk.surf[1][b]));
    }
    for (std::size_t b = 0; b < m; ++b) {
      if (!blk.valid[b]) {
        for (double* column :
             {&blk.surf[0][b], &blk.surf[1][b], &blk.total[b], &blk.static_[b], &blk.q[b],
              &blk.static_abs[b], &blk.speed[b], &blk.u[b], &blk.v[b], &blk.w[b]}) {
          *column = kNotAvailable;
        }
        continue;
      }
      const double ta = blk.ta[b], tb = blk.tb[b];
      const double scale = blk.speed[b] / std::sqrt(1.0 + ta * ta + tb * tb);
      blk.u[b] = scale;
      blk.v[b] = scale * tb;
      blk.w[b] = scale * ta;
      blk.static_abs[b] = std::isfinite(blk.reference[b]) ? blk.p_abs[b] : kNotAvailable;
      // A sample whose outputs are not finite, or whose absolute static pressure, or any hole's
      // absolute pressure, lies at or below vacuum, is unresolved (flag 8), never a number with
      // a lesser flag (issue 17; the hole's own pressure does not depend on the surface, which
      // a local surface extrapolates to finite values where a polynomial does not).
      const HolePressures& h = blk.hp[b];
      const double lowest = std::min({h.centre, h.right, h.left, h.down, h.up});
      const bool above_vacuum = !std::isfinite(blk.reference[b]) ||
                                (blk.p_abs[b] > 0.0 && lowest + blk.reference[b] > 0.0);
      const bool resolved = std::isfinite(blk.speed[b]) && std::isfinite(blk.u[b]) &&
                            std::isfinite(blk.v[b]) && std::isfinite(blk.w[b]) &&
                            std::isfinite(blk.total[b]) && std::isfinite(blk.static_[b]) &&
                            std::isfinite(blk.q[b]) && above_vacuum;
      if (!resolved) {
        for (double* column :
             {&blk.surf[0][b], &blk.surf[1][b], &blk.total[b], &blk.static_[b], &blk.q[b],
              &blk.static_abs[b], &blk.speed[b], &blk.u[b], &blk.v[b], &blk.w[b]}) {
          *column = kNotAvailable;
        }
        blk.flags[b] = kFlagInvalid;
        continue;
      }
      if (blk.c[b].denominator < cal_.min_denominator_fraction * blk.q[b]) {
        blk.flags[b] |= kFlagLowDenominator;
      }
      if (OutsideCone(ta, tb)) blk.flags[b] |= kFlagOutsideCone;
    }
  }

  const ProbeCalibration& cal_;
  const PressureSeries& p_;
  const FlowConditions& ref_;
  AmbientColumn reference_, temperature_, humidity_;
  double diameter_;
  std::vector<SpeedEvaluator> evaluators_;
  std::vector<double> speed_values_;
  double cone_limit_ = 0.0;
  bool fast_cone_ = false;
  double cone_tan2_lo_ = 0.0, cone_tan2_hi_ = 0.0;
  bool vapour_constant_ = true;
  double vapour_ = 0.0;
};

}  // namespace

void FlowSolution::Resize(std::size_t n) {
  for (auto* column : {&alpha_deg, &beta_deg, &total_pressure, &static_pressure, &dynamic_pressure,
                       &static_pressure_abs, &speed, &u, &v, &w}) {
    column->assign(n, kNotAvailable);
  }
  flags.assign(n, 0);
}

Status ApplyCalibrationInto(const ProbeCalibration& cal, const PressureSeries& p,
                            const ApplyOptions& options, FlowSolution& out, ApplySummary* summary) {
  auto columns = {&out.alpha_deg,
                  &out.beta_deg,
                  &out.total_pressure,
                  &out.static_pressure,
                  &out.dynamic_pressure,
                  &out.static_pressure_abs,
                  &out.speed,
                  &out.u,
                  &out.v,
                  &out.w};
  for (auto* column : columns) column->clear();
  out.flags.clear();
  if (auto ok = cal.Validate(); !ok) return ok;
  if (auto ok = CheckLengths(p); !ok) return ok;
  const std::size_t n = p.size();
  const Applier applier(cal, p, options.ambient);
  for (auto* column : columns) column->reserve(n);
  out.flags.reserve(n);
  ApplySummary sum;
  sum.samples = n;
  auto blk = std::make_unique<Block>();
  for (std::size_t start = 0; start < n; start += kBlock) {
    blk->m = std::min(kBlock, n - start);
    applier.Run(start, *blk);
    blk->AppendTo(out);
    for (std::size_t b = 0; b < blk->m; ++b) {
      const std::uint32_t f = blk->flags[b];
      sum.invalid += (f & kFlagInvalid) ? 1 : 0;
      sum.low_denominator += (f & kFlagLowDenominator) ? 1 : 0;
      sum.outside_cone += (f & kFlagOutsideCone) ? 1 : 0;
      sum.outside_speed += (f & kFlagOutsideSpeed) ? 1 : 0;
    }
  }
  if (summary != nullptr) *summary = sum;
  return {};
}

Result<FlowSolution> ApplyCalibration(const ProbeCalibration& cal, const PressureSeries& p,
                                      const ApplyOptions& options, ApplySummary* summary) {
  FlowSolution out;
  if (auto ok = ApplyCalibrationInto(cal, p, options, out, summary); !ok) {
    return std::unexpected(ok.error());
  }
  return out;
}

}  // namespace probecal
