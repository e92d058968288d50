#include "probecal/core/apply_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "probecal/core/atmosphere.hpp"
#include "probecal/core/units.hpp"

namespace probecal {
namespace {

constexpr int kMaxTerms = TermCount(kMaxSurfaceOrder);

// The four surfaces of one speed, laid out for a tight loop: one basis shared by all outputs
// (when they share their input scaling, as fitted surfaces do), coefficients zero-padded.
class SpeedEvaluator {
 public:
  explicit SpeedEvaluator(const SpeedCalibration& speed) : speed_(&speed) {
    if (speed.method != SurfaceMethod::kPolynomial) return;
    shared_ = true;
    for (const auto& s : speed.surfaces) {
      order_ = std::max(order_, s.order);
      shared_ = shared_ && s.scaling.centre == speed.surfaces[0].scaling.centre &&
                s.scaling.half_range == speed.surfaces[0].scaling.half_range;
    }
    terms_ = TermCount(order_);
    for (int j = 0; j < kSurfaceOutputCount; ++j) {
      const auto& c = speed.surfaces[j].coefficients;
      std::fill(coef_[j], coef_[j] + kMaxTerms, 0.0);
      std::copy(c.begin(), c.end(), coef_[j]);
    }
  }

  void Evaluate(double cp_yaw, double cp_pitch, double* out) const {
    const SpeedCalibration& s = *speed_;
    if (s.method == SurfaceMethod::kLocal) {
      s.local->Evaluate(cp_yaw, cp_pitch, std::span<double>(out, kSurfaceOutputCount));
      return;
    }
    if (!shared_) {
      for (int j = 0; j < kSurfaceOutputCount; ++j) out[j] = s.surfaces[j].Evaluate(cp_yaw, cp_pitch);
      return;
    }
    const InputScaling& sc = s.surfaces[0].scaling;
    double basis[kMaxTerms];
    SurfaceBasis(order_, sc.ScaleX(cp_yaw), sc.ScaleY(cp_pitch), basis);
    double a0 = 0.0, a1 = 0.0, a2 = 0.0, a3 = 0.0;
    for (int k = 0; k < terms_; ++k) {
      a0 += coef_[0][k] * basis[k];
      a1 += coef_[1][k] * basis[k];
      a2 += coef_[2][k] * basis[k];
      a3 += coef_[3][k] * basis[k];
    }
    out[0] = a0;
    out[1] = a1;
    out[2] = a2;
    out[3] = a3;
  }

 private:
  const SpeedCalibration* speed_;
  bool shared_ = false;
  int order_ = 0;
  int terms_ = 1;
  double coef_[kSurfaceOutputCount][kMaxTerms] = {};
};

double Pick(std::span<const double> column, std::size_t i, const std::optional<double>& override_,
            double fallback) {
  if (!column.empty()) return column[i];
  return override_ ? *override_ : fallback;
}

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

struct Ambient {
  double reference_abs;  // NaN when unknown
  double temperature_k;
  double rh_pct;
};

// Quantity of `variable` for a sample with dynamic pressure q and absolute static pressure p.
double SampleSpeedValue(SpeedVariable variable, double q, double p_abs, double rho, double t_k,
                        double diameter_m) {
  switch (variable) {
    case SpeedVariable::kDynamicPressure: return q;
    case SpeedVariable::kReynolds: {
      const double u = atmosphere::AirspeedFromDynamicPressure(q, p_abs, rho);
      return atmosphere::ReynoldsNumber(rho, u, diameter_m, t_k);
    }
    case SpeedVariable::kMach: break;
  }
  return atmosphere::MachFromDynamicPressure(q, p_abs);
}

}  // namespace

void FlowSolution::Resize(std::size_t n) {
  for (auto* column : {&alpha_deg, &beta_deg, &total_pressure, &static_pressure, &dynamic_pressure,
                  &static_pressure_abs, &speed, &u, &v, &w}) {
    column->assign(n, kNotAvailable);
  }
  flags.assign(n, 0);
}

Result<FlowSolution> ApplyCalibration(const ProbeCalibration& cal, const PressureSeries& p,
                                      const ApplyOptions& options, ApplySummary* summary) {
  if (auto ok = cal.Validate(); !ok) return std::unexpected(ok.error());
  if (auto ok = CheckLengths(p); !ok) return std::unexpected(ok.error());
  const std::size_t n = p.size();
  const std::size_t n_speeds = cal.speeds.size();
  std::vector<SpeedEvaluator> evaluators;
  std::vector<double> speed_values;
  for (const auto& s : cal.speeds) {
    evaluators.emplace_back(s);
    speed_values.push_back(cal.SpeedValue(s.conditions));
  }
  const FlowConditions& ref = cal.speeds[n_speeds / 2].conditions;
  const double diameter = cal.probe.tip.diameter_m.value_or(kNotAvailable);
  const double cone_limit = [&] {
    double widest = 0.0;
    for (const auto& s : cal.speeds) widest = std::max(widest, s.max_cone_deg);
    return widest + cal.cone_margin_deg;
  }();

  FlowSolution out;
  out.Resize(n);
  ApplySummary sum;
  sum.samples = n;
  for (std::size_t i = 0; i < n; ++i) {
    const HolePressures hp{p.centre[i], p.right[i], p.left[i], p.down[i], p.up[i]};
    const ProbeCoefficients c = ComputeCoefficients(cal.coefficients, hp);
    const Ambient amb{Pick(p.reference_pressure, i, options.ambient.reference_pressure_pa,
                           kNotAvailable),
                      Pick(p.temperature_k, i, options.ambient.temperature_k, ref.temperature_k),
                      Pick(p.relative_humidity, i, options.ambient.relative_humidity_pct,
                           ref.relative_humidity_pct)};
    if (!(c.denominator > 0.0) || !std::isfinite(c.cp_yaw) || !std::isfinite(c.cp_pitch) ||
        !std::isfinite(hp.centre)) {
      out.flags[i] = kFlagInvalid;
      ++sum.invalid;
      continue;
    }
    std::uint32_t flags = 0;
    double surf[kSurfaceOutputCount];
    double q = 0.0, p_abs = 0.0, rho = 0.0;
    TotalStatic ts;
    auto finish = [&](const double* values) {
      ts = ReconstructTotalStatic(c, hp.centre, values[2], values[3]);
      q = ts.total - ts.static_;
      p_abs = std::isfinite(amb.reference_abs) ? amb.reference_abs + ts.static_
                                               : ref.static_pressure_pa;
      rho = atmosphere::MoistAirDensity(p_abs, amb.temperature_k, amb.rh_pct);
    };
    if (n_speeds == 1) {
      evaluators[0].Evaluate(c.cp_yaw, c.cp_pitch, surf);
      finish(surf);
    } else {
      // Fixed point in the speed variable: interpolate between the bracketing speeds, recompute
      // the sample's own speed from the interpolated q, repeat until it settles.
      const std::size_t mid = n_speeds / 2;
      evaluators[mid].Evaluate(c.cp_yaw, c.cp_pitch, surf);
      finish(surf);
      double s = SampleSpeedValue(cal.speed_variable, q, p_abs, rho, amb.temperature_k, diameter);
      double lo_vals[kSurfaceOutputCount], hi_vals[kSurfaceOutputCount];
      std::size_t cached_lo = n_speeds, cached_hi = n_speeds;
      for (int iter = 0; iter < 8 && std::isfinite(s); ++iter) {
        std::size_t k = 0;
        while (k + 2 < n_speeds && s > speed_values[k + 1]) ++k;
        const double t =
            std::clamp((s - speed_values[k]) / (speed_values[k + 1] - speed_values[k]), 0.0, 1.0);
        if (cached_lo != k) evaluators[k].Evaluate(c.cp_yaw, c.cp_pitch, lo_vals);
        if (cached_hi != k + 1) evaluators[k + 1].Evaluate(c.cp_yaw, c.cp_pitch, hi_vals);
        cached_lo = k;
        cached_hi = k + 1;
        for (int j = 0; j < kSurfaceOutputCount; ++j) {
          surf[j] = (1.0 - t) * lo_vals[j] + t * hi_vals[j];
        }
        finish(surf);
        const double s_new =
            SampleSpeedValue(cal.speed_variable, q, p_abs, rho, amb.temperature_k, diameter);
        const bool settled = std::abs(s_new - s) <= 1e-10 * std::abs(s);
        s = s_new;
        if (settled) break;
      }
      const double span = speed_values.back() - speed_values.front();
      if (!(s >= speed_values.front() - 0.02 * span && s <= speed_values.back() + 0.02 * span)) {
        flags |= kFlagOutsideSpeed;
      }
    }
    const double alpha = units::DegToRad(surf[0]);
    const double beta = units::DegToRad(surf[1]);
    const double ta = std::tan(alpha);
    const double tb = std::tan(beta);
    const double d2 = 1.0 + ta * ta + tb * tb;
    const double speed = atmosphere::AirspeedFromDynamicPressure(q, p_abs, rho);
    const double scale = speed / std::sqrt(d2);
    if (c.denominator < cal.min_denominator_fraction * q) flags |= kFlagLowDenominator;
    if (units::RadToDeg(std::atan(std::sqrt(ta * ta + tb * tb))) > cone_limit) {
      flags |= kFlagOutsideCone;
    }
    out.alpha_deg[i] = surf[0];
    out.beta_deg[i] = surf[1];
    out.total_pressure[i] = ts.total;
    out.static_pressure[i] = ts.static_;
    out.dynamic_pressure[i] = q;
    if (std::isfinite(amb.reference_abs)) out.static_pressure_abs[i] = p_abs;
    out.speed[i] = speed;
    out.u[i] = scale;
    out.v[i] = scale * tb;
    out.w[i] = scale * ta;
    out.flags[i] = flags;
    sum.low_denominator += (flags & kFlagLowDenominator) ? 1 : 0;
    sum.outside_cone += (flags & kFlagOutsideCone) ? 1 : 0;
    sum.outside_speed += (flags & kFlagOutsideSpeed) ? 1 : 0;
  }
  if (summary != nullptr) *summary = sum;
  return out;
}

}  // namespace probecal
