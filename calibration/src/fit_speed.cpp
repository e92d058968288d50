#include "fit_speed.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "probecal/core/coefficients.hpp"
#include "probecal/core/statistics.hpp"

namespace probecal::calibration {

Status OutlierOptions::Validate() const {
  if (!(threshold_sigma >= 3.0)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "outlier threshold must be at least 3 robust sigma");
  }
  if (!(min_sigma_angle_deg >= 0.0) || !(min_sigma_coefficient >= 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "outlier sigma floors must be >= 0");
  }
  if (!(max_fraction >= 0.0 && max_fraction < 0.5)) {
    return MakeError(ErrorCode::kInvalidArgument, "outlier fraction must lie in [0, 0.5)");
  }
  return {};
}

Eigen::RowVectorXd RobustSigma(const Eigen::MatrixXd& residuals, const Eigen::RowVectorXd& floor) {
  Eigen::RowVectorXd sigma(residuals.cols());
  for (Eigen::Index j = 0; j < residuals.cols(); ++j) {
    std::vector<double> v;
    for (Eigen::Index i = 0; i < residuals.rows(); ++i) {
      if (std::isfinite(residuals(i, j))) v.push_back(residuals(i, j));
    }
    if (v.empty()) {
      sigma(j) = std::numeric_limits<double>::infinity();
      continue;
    }
    const double median = stats::Median(v);
    for (double& x : v) x = std::abs(x - median);
    sigma(j) = std::max({1.4826 * stats::Median(v), floor(j), 1e-12});
  }
  return sigma;
}

std::vector<PointScore> ScorePoints(const Eigen::MatrixXd& residuals,
                                    const Eigen::RowVectorXd& floor) {
  const Eigen::RowVectorXd sigma = RobustSigma(residuals, floor);
  Eigen::RowVectorXd median(residuals.cols());
  for (Eigen::Index j = 0; j < residuals.cols(); ++j) {
    std::vector<double> v;
    for (Eigen::Index i = 0; i < residuals.rows(); ++i) {
      if (std::isfinite(residuals(i, j))) v.push_back(residuals(i, j));
    }
    median(j) = v.empty() ? 0.0 : stats::Median(v);
  }
  std::vector<PointScore> out(static_cast<std::size_t>(residuals.rows()));
  for (Eigen::Index i = 0; i < residuals.rows(); ++i) {
    PointScore& s = out[static_cast<std::size_t>(i)];
    s.score = -1.0;
    for (Eigen::Index j = 0; j < residuals.cols(); ++j) {
      const double r = residuals(i, j);
      const double z = std::isfinite(r) ? std::abs(r - median(j)) / sigma(j)
                                        : std::numeric_limits<double>::infinity();
      if (z > s.score) {
        s = PointScore{z, static_cast<int>(j), r};
      }
    }
  }
  return out;
}

namespace detail {

FitTable BuildFitTable(const CalibrationPoints& pts, CoefficientDefinition def,
                       double min_fraction) {
  FitTable t;
  const std::size_t n = pts.size();
  t.targets.resize(static_cast<Eigen::Index>(n), kSurfaceOutputCount);
  for (std::size_t i = 0; i < n; ++i) {
    const HolePressures hp{pts.centre[i], pts.right[i], pts.left[i], pts.down[i], pts.up[i]};
    const ProbeCoefficients c = ComputeCoefficients(def, hp);
    const double q = pts.total_pressure[i] - pts.static_pressure[i];
    if (!(c.denominator > 0.0)) t.beyond_definition.push_back(i);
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

namespace {
// The local surface a polynomial fit's outlier pass compares with (the most common choice of
// the leave-one-out selection on the bundled files).
constexpr LocalFitSetting kOutlierReferenceSetting{18, 2};

Status FitPolynomials(SpeedCandidates& c, const SurfaceSamples& samples, const FitOptions& o) {
  const bool fixed = o.order && o.method == SurfaceMethod::kPolynomial;
  std::vector<int> orders(kSurfaceOutputCount, fixed ? *o.order : 0);
  if (!fixed) {
    auto sel = SelectOrdersByCrossValidation(samples, c.scaling, o.cross_validation);
    if (!sel) return std::unexpected(sel.error());
    orders = sel->orders;
    c.cv_rmse = sel->cv_rmse;
    c.cv_min_order = sel->min_order;
  }
  auto surfaces = FitPolynomialSurfaces(samples, c.scaling, orders);
  if (!surfaces) return std::unexpected(surfaces.error());
  auto loo = PolynomialLeaveOneOutResiduals(samples, c.scaling, orders);
  if (!loo) return std::unexpected(loo.error());
  for (int j = 0; j < kSurfaceOutputCount; ++j) c.surfaces[j] = std::move((*surfaces)[j]);
  c.loo_poly = std::move(*loo);
  c.has_poly = true;
  return {};
}

Status FitLocal(SpeedCandidates& c, const SurfaceSamples& samples, const FitOptions& o) {
  LocalSurfaceOptions lo = o.local;
  if (o.order && o.method == SurfaceMethod::kLocal) lo.degree_candidates = {*o.order};
  if (o.method == SurfaceMethod::kPolynomial) lo.fixed = {kOutlierReferenceSetting};
  auto local = LocalSurface::Build(samples, c.scaling, lo);
  if (!local) return std::unexpected(local.error());
  c.loo_local = local->LeaveOneOutResiduals();
  c.local = std::make_shared<const LocalSurface>(std::move(*local));
  c.has_local = true;
  return {};
}

}  // namespace

Result<SpeedCandidates> FitCandidates(const CalibrationPoints& points, const FitOptions& o,
                                      const std::string& source) {
  SpeedCandidates c;
  c.table = BuildFitTable(points, o.coefficients, o.min_denominator_fraction);
  c.cone_deg = points.cone_deg;
  if (!c.table.beyond_definition.empty()) {
    return std::unexpected(Error{ErrorCode::kNumerical,
                                 "coefficient denominator is not positive (P_centre <= side "
                                 "mean): the point is beyond this coefficient definition",
                                 source, points.source_line[c.table.beyond_definition[0]], -1});
  }
  const FitTable& t = c.table;
  const SurfaceSamples samples{t.x, t.y, &t.targets};
  c.scaling = InputScaling::FromData(t.x, t.y);
  // The method not asked for is fitted too when the outlier pass needs it (a point is bad only
  // when it is an outlier under both); then a failure of it is not the fit's (too few points
  // for it), and with poly the local surface is built with one fixed setting instead of its
  // selection.
  const bool both = o.method == SurfaceMethod::kAuto || o.outliers.enabled;
  const Status poly =
      o.method != SurfaceMethod::kLocal || both ? FitPolynomials(c, samples, o) : Status{};
  const Status local =
      o.method != SurfaceMethod::kPolynomial || both ? FitLocal(c, samples, o) : Status{};
  // Auto needs both: a user error (too many folds, say) is never hidden by the other method.
  for (const Status* needed : {&poly, &local}) {
    const bool is_poly = needed == &poly;
    const bool asked =
        o.method == SurfaceMethod::kAuto || (o.method == SurfaceMethod::kPolynomial) == is_poly;
    if (asked && !*needed) return std::unexpected(needed->error().At(source));
  }
  return c;
}

std::string DescribeResidual(std::string_view name, std::string_view unit, double residual,
                             double score) {
  char text[160];
  std::snprintf(text, sizeof text, "%.*s residual %+.4g%s%.*s (%.0f robust sigma)",
                static_cast<int>(name.size()), name.data(), residual, unit.empty() ? "" : " ",
                static_cast<int>(unit.size()), unit.data(), score);
  return text;
}

std::vector<FlaggedIndex> FlagCalibrationPoints(const SpeedCandidates& c,
                                                const OutlierOptions& options) {
  std::vector<PointScore> score;
  for (const Eigen::MatrixXd* loo : {&c.loo_poly, &c.loo_local}) {
    if (loo->size() == 0) continue;
    const double a = options.min_sigma_angle_deg, k = options.min_sigma_coefficient;
    std::vector<PointScore> s = ScorePoints(*loo, Eigen::RowVector4d(a, a, k, k));
    if (score.empty()) {
      score = std::move(s);
      continue;
    }
    // An outlier under every method: the smaller score decides.
    for (std::size_t i = 0; i < score.size(); ++i) {
      if (s[i].score < score[i].score) score[i] = s[i];
    }
  }
  std::vector<FlaggedIndex> out;
  for (std::size_t i = 0; i < score.size(); ++i) {
    if (!(score[i].score > options.threshold_sigma)) continue;
    const int j = score[i].column;
    out.push_back(
        {i, score[i],
         DescribeResidual(OutputName(j), j < 2 ? "deg" : "", score[i].residual, score[i].score)});
  }
  return out;
}

Eigen::RowVectorXd LeaveOneOutSse(const Eigen::MatrixXd& residuals,
                                  const std::vector<double>& cone_deg, double max_cone_deg) {
  Eigen::RowVectorXd sse = Eigen::RowVectorXd::Zero(residuals.cols());
  for (Eigen::Index j = 0; j < residuals.cols(); ++j) {
    for (Eigen::Index i = 0; i < residuals.rows(); ++i) {
      if (!(cone_deg[static_cast<std::size_t>(i)] <= max_cone_deg)) continue;
      const double r = residuals(i, j);
      sse(j) += std::isfinite(r) ? r * r : std::numeric_limits<double>::infinity();
    }
  }
  return sse;
}

SpeedCalibration MakeSpeedCalibration(SpeedCandidates c, const OutputMethods& methods) {
  SpeedCalibration s;
  s.methods = methods;
  if (s.UsesPolynomials()) {
    s.surfaces = std::move(c.surfaces);
    s.cv_rmse = std::move(c.cv_rmse);
    s.cv_min_order = c.cv_min_order;
  }
  if (s.UsesLocal()) s.local = std::move(c.local);
  return s;
}

}  // namespace detail
}  // namespace probecal::calibration
