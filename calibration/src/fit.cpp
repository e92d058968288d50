#include "probecal/calibration/fit.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include <Eigen/Core>

#include "fit_speed.hpp"
#include "probecal/core/atmosphere.hpp"
#include "probecal/core/coefficients.hpp"

namespace probecal::calibration {
namespace {

double Mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? kNotAvailable : s / static_cast<double>(v.size());
}

// A fit point left out, as the report lists it.
FlaggedPoint Flagged(const CalibrationPoints& pts, std::size_t i, const std::string& source,
                     const detail::FlaggedIndex& f) {
  return FlaggedPoint{
      pts.source_line[i],
      source,
      pts.alpha_deg[i],
      pts.beta_deg[i],
      f.score.score == HUGE_VAL ? "denominator" : std::string(OutputName(f.score.column)),
      f.score.residual,
      f.score.score,
      f.reason};
}

// One speed's candidates, fitted again without the calibration points that are outliers under
// every candidate (issue 21); the flagged ones are appended to `report`.
Result<detail::SpeedCandidates> FitWithoutOutliers(const SpeedData& data, const FitOptions& o,
                                                   SpeedFitReport& report) {
  CalibrationPoints pts = data.fit;
  if (o.outliers.enabled) {
    // Points beyond the coefficient definition cannot be fitted at all: flagged first.
    const detail::FitTable t =
        detail::BuildFitTable(pts, o.coefficients, o.min_denominator_fraction);
    std::vector<bool> keep(pts.size(), true);
    for (std::size_t i : t.beyond_definition) {
      keep[i] = false;
      report.flagged_fit.push_back(Flagged(pts, i, data.source,
                                           {i,
                                            {HUGE_VAL, 0, 0.0},
                                            "coefficient denominator not positive (P_centre <= "
                                            "side mean): beyond the coefficient definition"}));
    }
    if (!t.beyond_definition.empty()) pts = pts.Where(keep);
  }
  auto c = detail::FitCandidates(pts, o, data.source);
  if (!c || !o.outliers.enabled) return c;
  const std::vector<detail::FlaggedIndex> flagged = detail::FlagCalibrationPoints(*c, o.outliers);
  if (flagged.empty()) return c;
  std::vector<bool> keep(pts.size(), true);
  for (const auto& f : flagged) {
    keep[f.index] = false;
    report.flagged_fit.push_back(Flagged(pts, f.index, data.source, f));
  }
  return detail::FitCandidates(pts.Where(keep), o, data.source);
}

// Per output the method with the smaller leave-one-out error over all speeds (auto), so that
// every speed of a calibration evaluates an output the same way.
OutputMethods ChooseMethods(const std::vector<detail::SpeedCandidates>& candidates,
                            SurfaceMethod method, double max_cone_deg) {
  OutputMethods methods{};
  if (method != SurfaceMethod::kAuto) {
    methods.fill(method);
    return methods;
  }
  Eigen::RowVectorXd poly = Eigen::RowVectorXd::Zero(kSurfaceOutputCount);
  Eigen::RowVectorXd local = poly;
  for (const auto& c : candidates) {
    // A method that could not be fitted at some speed is not a candidate.
    poly += c.has_poly ? detail::LeaveOneOutSse(c.loo_poly, c.cone_deg, max_cone_deg)
                       : Eigen::RowVectorXd::Constant(kSurfaceOutputCount, HUGE_VAL);
    local += c.has_local ? detail::LeaveOneOutSse(c.loo_local, c.cone_deg, max_cone_deg)
                         : Eigen::RowVectorXd::Constant(kSurfaceOutputCount, HUGE_VAL);
  }
  for (int j = 0; j < kSurfaceOutputCount; ++j) {
    methods[j] = local(j) < poly(j) ? SurfaceMethod::kLocal : SurfaceMethod::kPolynomial;
  }
  return methods;
}

// This speed's validation report with all points and without the flagged ones (errors beyond
// the threshold in robust sigmas of alpha, beta or q); returns the points kept.
Result<CalibrationPoints> ValidateAndFlag(const ProbeCalibration& cal, const CalibrationPoints& val,
                                          const std::string& source, const FitOptions& o,
                                          SpeedFitReport& r) {
  auto est = ApplyCalibration(cal, val.Series());
  if (!est) return std::unexpected(est.error());
  const std::vector<double> q = val.DynamicPressure();
  r.validation =
      BuildValidationReport(ValidationTruth{val.alpha_deg, val.beta_deg, q}, *est, o.bin_width_deg);
  r.validation_without_flagged = r.validation;
  if (!o.outliers.enabled) return val;
  Eigen::MatrixXd errors(static_cast<Eigen::Index>(val.size()), 3);
  for (std::size_t i = 0; i < val.size(); ++i) {
    const auto row = static_cast<Eigen::Index>(i);
    errors(row, 0) = est->alpha_deg[i] - val.alpha_deg[i];
    errors(row, 1) = est->beta_deg[i] - val.beta_deg[i];
    errors(row, 2) = est->dynamic_pressure[i] / q[i] - 1.0;
  }
  const double a = o.outliers.min_sigma_angle_deg;
  const std::vector<PointScore> scores =
      ScorePoints(errors, Eigen::RowVector3d(a, a, o.outliers.min_sigma_coefficient));
  std::vector<bool> keep(val.size(), true);
  static constexpr std::string_view kNames[] = {"alpha_deg", "beta_deg", "q_rel"};
  for (std::size_t i = 0; i < val.size(); ++i) {
    const PointScore& s = scores[i];
    // A point the calibration cannot resolve is counted as invalid, not flagged.
    if (!std::isfinite(s.residual) || !(s.score > o.outliers.threshold_sigma)) continue;
    keep[i] = false;
    r.flagged_validation.push_back(
        {val.source_line[i], source, val.alpha_deg[i], val.beta_deg[i],
         std::string(kNames[s.column]), s.residual, s.score,
         detail::DescribeResidual(kNames[s.column], s.column < 2 ? "deg" : "", s.residual,
                                  s.score)});
  }
  if (r.flagged_validation.empty()) return val;
  CalibrationPoints clean = val.Where(keep);
  auto rep = ValidateCalibration(cal, clean, o.bin_width_deg);
  if (!rep) return std::unexpected(rep.error());
  r.validation_without_flagged = std::move(*rep);
  return clean;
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
  if (auto ok = outliers.Validate(); !ok) return ok;
  if (order && method == SurfaceMethod::kAuto) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "order " + std::to_string(*order) +
                         ": a fixed order needs method poly (order 1..8) or local (degree 1..3), "
                         "not auto");
  }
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
  std::vector<SpeedFitReport> reports(speeds.size());
  std::vector<detail::SpeedCandidates> candidates;
  const double steps = static_cast<double>(speeds.size()) + 1.0;
  for (std::size_t k = 0; k < speeds.size(); ++k) {
    if (!ReportProgress(progress, static_cast<double>(k) / steps, "fitting " + speeds[k].source)) {
      return MakeError(ErrorCode::kCancelled, "fit cancelled");
    }
    auto c = FitWithoutOutliers(speeds[k], options, reports[k]);
    if (!c) return std::unexpected(c.error());
    candidates.push_back(std::move(*c));
  }
  const OutputMethods methods =
      ChooseMethods(candidates, options.method, options.validation_max_cone_deg);
  for (std::size_t k = 0; k < speeds.size(); ++k) {
    SpeedFitReport& r = reports[k];
    const detail::SpeedCandidates& c = candidates[k];
    const auto n = static_cast<double>(c.table.x.size());
    const Eigen::RowVectorXd poly = detail::LeaveOneOutSse(c.loo_poly, c.cone_deg, HUGE_VAL);
    const Eigen::RowVectorXd local = detail::LeaveOneOutSse(c.loo_local, c.cone_deg, HUGE_VAL);
    for (int j = 0; j < kSurfaceOutputCount; ++j) {
      r.loo_rmse_poly[j] = c.has_poly ? std::sqrt(poly(j) / n) : kNotAvailable;
      r.loo_rmse_local[j] = c.has_local ? std::sqrt(local(j) / n) : kNotAvailable;
    }
    r.low_denominator_fit_points = c.table.low_denominator;
    r.n_fit = c.table.x.size();
    const double max_fraction = options.outliers.max_fraction;
    if (static_cast<double>(r.flagged_fit.size()) > max_fraction * speeds[k].fit.size()) {
      result.gate.passed = false;
      result.gate.failures.push_back(
          speeds[k].source + ": " + std::to_string(r.flagged_fit.size()) + " of " +
          std::to_string(speeds[k].fit.size()) + " calibration points flagged as bad (more than " +
          std::to_string(static_cast<int>(std::lround(100.0 * max_fraction))) + " %)");
    }
    SpeedCalibration s = detail::MakeSpeedCalibration(std::move(candidates[k]), methods);
    s.conditions = ConditionsFromPoints(speeds[k].fit, speeds[k].mach_nominal, probe);
    s.n_fit = static_cast<int>(r.n_fit);
    const auto& cone = speeds[k].fit.cone_deg;
    s.max_cone_deg = cone.empty() ? 0.0 : *std::ranges::max_element(cone);
    cal.speeds.push_back(std::move(s));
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
  CalibrationPoints pooled_clean;
  for (std::size_t idx = 0; idx < order.size(); ++idx) {
    const SpeedData& d = speeds[order[idx]];
    SpeedFitReport r = std::move(reports[order[idx]]);
    r.source = d.source;
    r.mach_nominal = d.mach_nominal;
    r.orders = cal.speeds[idx].Orders();
    r.methods = cal.speeds[idx].methods;
    const CalibrationPoints val = d.validation.WithMaxCone(options.validation_max_cone_deg);
    r.n_validation = val.size();
    if (val.size() > 0) {
      auto rep = ValidateAndFlag(cal, val, d.source, options, r);
      if (!rep) return std::unexpected(rep.error());
      Append(pooled_clean, *rep);
    } else {
      result.warnings.push_back(d.source + ": no validation points within " +
                                std::to_string(options.validation_max_cone_deg) + " deg cone");
    }
    if (!r.flagged_fit.empty()) {
      result.warnings.push_back(d.source + ": " + std::to_string(r.flagged_fit.size()) +
                                " calibration points flagged as bad and left out of the fit");
    }
    if (!r.flagged_validation.empty()) {
      result.warnings.push_back(d.source + ": " + std::to_string(r.flagged_validation.size()) +
                                " validation points flagged as bad (reported with and without)");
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
  result.validation_without_flagged = result.validation;
  if (pooled_clean.size() != pooled.size() && pooled_clean.size() > 0) {
    auto rep = ValidateCalibration(cal, pooled_clean, options.bin_width_deg);
    if (!rep) return std::unexpected(rep.error());
    result.validation_without_flagged = std::move(*rep);
  }
  GateVerdict verdict = EvaluateGate(options.gate, options.outliers.gate_without_flagged_validation
                                                       ? result.validation_without_flagged
                                                       : result.validation);
  verdict.passed = verdict.passed && result.gate.passed;
  verdict.failures.insert(verdict.failures.end(), result.gate.failures.begin(),
                          result.gate.failures.end());
  result.gate = std::move(verdict);
  ReportProgress(progress, 1.0, "done");
  return result;
}

}  // namespace probecal::calibration
