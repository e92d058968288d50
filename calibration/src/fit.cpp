#include "probecal/calibration/fit.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include <Eigen/Core>

#include "probecal/core/atmosphere.hpp"
#include "probecal/core/coefficients.hpp"

namespace probecal::calibration {
namespace {

double Mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? kNotAvailable : s / static_cast<double>(v.size());
}

// Coefficient inputs (x = Cp_yaw, y = Cp_pitch) and the four fit targets of each point.
struct FitTable {
  std::vector<double> x, y;
  Eigen::MatrixXd targets;
  std::size_t low_denominator = 0;
};

Result<FitTable> BuildFitTable(const CalibrationPoints& pts, CoefficientDefinition def,
                               double min_fraction, const std::string& source) {
  FitTable t;
  const std::size_t n = pts.size();
  t.targets.resize(static_cast<Eigen::Index>(n), kSurfaceOutputCount);
  for (std::size_t i = 0; i < n; ++i) {
    const HolePressures hp{pts.centre[i], pts.right[i], pts.left[i], pts.down[i], pts.up[i]};
    const ProbeCoefficients c = ComputeCoefficients(def, hp);
    const double q = pts.total_pressure[i] - pts.static_pressure[i];
    if (!(c.denominator > 0.0)) {
      return std::unexpected(Error{ErrorCode::kNumerical,
                                   "coefficient denominator is not positive (P_centre <= side "
                                   "mean): the point is beyond this coefficient definition",
                                   source, pts.source_line[i], -1});
    }
    if (c.denominator < min_fraction * q) ++t.low_denominator;
    t.x.push_back(c.cp_yaw);
    t.y.push_back(c.cp_pitch);
    const auto r = static_cast<Eigen::Index>(i);
    t.targets(r, 0) = pts.alpha_deg[i];
    t.targets(r, 1) = pts.beta_deg[i];
    t.targets(r, 2) = CpTotal(c, hp.centre, pts.total_pressure[i]);
    t.targets(r, 3) = CpStatic(c, pts.static_pressure[i]);
  }
  return t;
}

Result<SpeedCalibration> FitSpeed(const SpeedData& data, const FitOptions& o,
                                  const ProbeDescription& probe, std::size_t* low_denominator) {
  auto table = BuildFitTable(data.fit, o.coefficients, o.min_denominator_fraction, data.source);
  if (!table) return std::unexpected(table.error());
  *low_denominator = table->low_denominator;
  SpeedCalibration s;
  s.conditions = ConditionsFromPoints(data.fit, data.mach_nominal, probe);
  s.method = o.method;
  s.n_fit = static_cast<int>(data.fit.size());
  s.max_cone_deg = data.fit.cone_deg.empty() ? 0.0 : *std::ranges::max_element(data.fit.cone_deg);
  const SurfaceSamples samples{table->x, table->y, &table->targets};
  const InputScaling scaling = InputScaling::FromData(table->x, table->y);
  auto named = [&](const Error& e) { return std::unexpected(e.At(data.source)); };

  if (o.method == SurfaceMethod::kLocal) {
    LocalSurfaceOptions lo = o.local;
    if (o.order) {
      lo.degree_candidates = {*o.order};
    }
    auto local = LocalSurface::Build(samples, scaling, lo);
    if (!local) return named(local.error());
    s.local = std::make_shared<const LocalSurface>(std::move(*local));
    return s;
  }
  std::vector<int> orders(kSurfaceOutputCount, o.order.value_or(0));
  if (!o.order) {
    auto sel = SelectOrdersByCrossValidation(samples, scaling, o.cross_validation);
    if (!sel) return named(sel.error());
    orders = sel->orders;
    s.cv_rmse = sel->cv_rmse;
    s.cv_min_order = sel->min_order;
  }
  auto surfaces = FitPolynomialSurfaces(samples, scaling, orders);
  if (!surfaces) return named(surfaces.error());
  for (int j = 0; j < kSurfaceOutputCount; ++j) s.surfaces[j] = std::move((*surfaces)[j]);
  return s;
}

void Append(CalibrationPoints& to, const CalibrationPoints& from) {
  auto cat = [](auto& a, const auto& b) { a.insert(a.end(), b.begin(), b.end()); };
  cat(to.alpha_deg, from.alpha_deg);
  cat(to.beta_deg, from.beta_deg);
  cat(to.cone_deg, from.cone_deg);
  cat(to.roll_deg, from.roll_deg);
  cat(to.centre, from.centre);
  cat(to.right, from.right);
  cat(to.left, from.left);
  cat(to.down, from.down);
  cat(to.up, from.up);
  cat(to.total_pressure, from.total_pressure);
  cat(to.static_pressure, from.static_pressure);
  cat(to.reference_abs, from.reference_abs);
  cat(to.temperature_k, from.temperature_k);
  cat(to.relative_humidity, from.relative_humidity);
  cat(to.source_line, from.source_line);
}

}  // namespace

Status FitOptions::Validate() const {
  if (order) {
    const int hi = method == SurfaceMethod::kLocal ? 3 : kMaxSurfaceOrder;
    if (*order < 1 || *order > hi) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "order " + std::to_string(*order) + " outside 1.." + std::to_string(hi) +
                           " for method " + std::string(ToString(method)));
    }
  }
  if (auto ok = cross_validation.Validate(); !ok) return ok;
  if (auto ok = local.Validate(); !ok) return ok;
  if (!(min_denominator_fraction >= 0.0 && min_denominator_fraction < 1.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "min denominator fraction must lie in [0, 1)");
  }
  if (!(validation_max_cone_deg > 0.0 && validation_max_cone_deg < 90.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "validation cone limit must lie in (0, 90) deg");
  }
  if (!(bin_width_deg > 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "bin width must be > 0 deg");
  }
  return {};
}

FlowConditions ConditionsFromPoints(const CalibrationPoints& pts, double mach_nominal,
                                    const ProbeDescription& probe) {
  FlowConditions c;
  c.mach_nominal = mach_nominal;
  const std::vector<double> q = pts.DynamicPressure();
  std::vector<double> p_static(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    p_static[i] = pts.reference_abs[i] + pts.static_pressure[i];
  }
  c.dynamic_pressure_pa = Mean(q);
  c.static_pressure_pa = Mean(p_static);
  c.temperature_k = Mean(pts.temperature_k);
  c.relative_humidity_pct = Mean(pts.relative_humidity);
  c.density_kg_m3 =
      atmosphere::MoistAirDensity(c.static_pressure_pa, c.temperature_k, c.relative_humidity_pct);
  c.mach = atmosphere::MachFromDynamicPressure(c.dynamic_pressure_pa, c.static_pressure_pa);
  c.speed_m_s = atmosphere::AirspeedFromDynamicPressure(c.dynamic_pressure_pa, c.static_pressure_pa,
                                                        c.density_kg_m3);
  if (probe.tip.diameter_m) {
    c.reynolds = atmosphere::ReynoldsNumber(c.density_kg_m3, c.speed_m_s, *probe.tip.diameter_m,
                                            c.temperature_k);
  }
  return c;
}

Result<ValidationReport> ValidateCalibration(const ProbeCalibration& cal,
                                             const CalibrationPoints& pts, double bin_width_deg) {
  auto est = ApplyCalibration(cal, pts.Series());
  if (!est) return std::unexpected(est.error());
  const std::vector<double> q = pts.DynamicPressure();
  return BuildValidationReport(ValidationTruth{pts.alpha_deg, pts.beta_deg, q}, *est,
                               bin_width_deg);
}

Result<FitResult> FitProbeCalibration(const ProbeDescription& probe,
                                      const std::vector<SpeedData>& speeds,
                                      const FitOptions& options, const ProgressCallback& progress) {
  if (auto ok = options.Validate(); !ok) return std::unexpected(ok.error());
  if (auto ok = probe.Validate(); !ok) return std::unexpected(ok.error());
  if (speeds.empty()) return MakeError(ErrorCode::kInvalidArgument, "no calibration data");
  FitResult result;
  ProbeCalibration& cal = result.calibration;
  cal.probe = probe;
  cal.coefficients = options.coefficients;
  cal.min_denominator_fraction = options.min_denominator_fraction;
  cal.speed_variable = options.speed_variable;
  std::vector<std::size_t> low(speeds.size());
  const double steps = static_cast<double>(speeds.size()) + 1.0;
  for (std::size_t k = 0; k < speeds.size(); ++k) {
    if (!ReportProgress(progress, static_cast<double>(k) / steps, "fitting " + speeds[k].source)) {
      return MakeError(ErrorCode::kCancelled, "fit cancelled");
    }
    auto s = FitSpeed(speeds[k], options, probe, &low[k]);
    if (!s) return std::unexpected(s.error());
    cal.speeds.push_back(std::move(*s));
  }
  // Keep each speed's data next to its calibration while sorting.
  std::vector<std::size_t> order(speeds.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::ranges::stable_sort(order, {},
                           [&](std::size_t k) { return cal.SpeedValue(cal.speeds[k].conditions); });
  std::vector<SpeedCalibration> sorted;
  for (std::size_t k : order) sorted.push_back(cal.speeds[k]);
  cal.speeds = std::move(sorted);
  if (auto ok = cal.Validate(); !ok) return std::unexpected(ok.error());

  if (!ReportProgress(progress, (steps - 1.0) / steps, "validating")) {
    return MakeError(ErrorCode::kCancelled, "fit cancelled");
  }
  CalibrationPoints pooled;
  for (std::size_t idx = 0; idx < order.size(); ++idx) {
    const SpeedData& d = speeds[order[idx]];
    SpeedFitReport r;
    r.source = d.source;
    r.mach_nominal = d.mach_nominal;
    r.orders = cal.speeds[idx].Orders();
    r.n_fit = d.fit.size();
    r.low_denominator_fit_points = low[order[idx]];
    const CalibrationPoints val = d.validation.WithMaxCone(options.validation_max_cone_deg);
    r.n_validation = val.size();
    if (val.size() > 0) {
      auto rep = ValidateCalibration(cal, val, options.bin_width_deg);
      if (!rep) return std::unexpected(rep.error());
      r.validation = std::move(*rep);
    } else {
      result.warnings.push_back(d.source + ": no validation points within " +
                                std::to_string(options.validation_max_cone_deg) + " deg cone");
    }
    if (r.low_denominator_fit_points > 0) {
      result.warnings.push_back(d.source + ": " + std::to_string(r.low_denominator_fit_points) +
                                " fit points have a coefficient denominator below " +
                                std::to_string(options.min_denominator_fraction) + " q");
    }
    Append(pooled, val);
    result.n_fit += r.n_fit;
    result.n_validation += r.n_validation;
    result.speeds.push_back(std::move(r));
  }
  if (pooled.size() > 0) {
    auto rep = ValidateCalibration(cal, pooled, options.bin_width_deg);
    if (!rep) return std::unexpected(rep.error());
    result.validation = std::move(*rep);
  }
  result.gate = EvaluateGate(options.gate, result.validation);
  ReportProgress(progress, 1.0, "done");
  return result;
}

}  // namespace probecal::calibration
