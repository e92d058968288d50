// Reading the report part of the MATLAB export: pooled and per-speed validation statistics with
// their bins, the speed reports, warnings (a cell of char) and provenance.
#include "calibration_mat_read.hpp"
#include "export_common.hpp"

namespace probecal::calibration::mat_read {
namespace {

using mat::Indexed;
constexpr std::int64_t kMaxCount = std::int64_t{1} << 53;  // integers exact in a double

// The statistics struct `name` of struct `s` (element `index`).
Result<ErrorStats> Stats(const mat::Reader& rd, matvar_t* s, const std::string& path,
                         const char* name, std::size_t index = 0) {
  PROBECAL_EXPORT_GET(v, rd.Member(s, path, name, index));
  auto count = rd.StructCount(s, path);
  const bool array = count && (*count > 1 || index > 0);
  const std::string p = (array ? Indexed(path, index) : path) + "." + name;
  ErrorStats st;
  PROBECAL_EXPORT_GET(n, rd.Integer(*v, p, "n", 0, kMaxCount));
  PROBECAL_EXPORT_GET(invalid, rd.Integer(*v, p, "invalid", 0, kMaxCount));
  PROBECAL_EXPORT_GET(rmse, rd.Number(*v, p, "rmse"));
  PROBECAL_EXPORT_GET(mx, rd.Number(*v, p, "max"));
  PROBECAL_EXPORT_GET(p95, rd.Number(*v, p, "p95"));
  PROBECAL_EXPORT_GET(bias, rd.Number(*v, p, "bias"));
  st.n = static_cast<std::size_t>(*n);
  st.invalid = static_cast<std::size_t>(*invalid);
  st.rmse = *rmse;
  st.max_abs = *mx;
  st.p95_abs = *p95;
  st.bias = *bias;
  return st;
}

Result<ValidationReport> Validation(const mat::Reader& rd, matvar_t* v, const std::string& p) {
  ValidationReport r;
  PROBECAL_EXPORT_GET(n, rd.Integer(v, p, "n_points", 0, kMaxCount));
  PROBECAL_EXPORT_GET(width, rd.Number(v, p, "bin_width_deg"));
  r.n_points = static_cast<std::size_t>(*n);
  r.bin_width_deg = *width;
  for (auto [slot, key] : {std::pair{&r.alpha_deg, "alpha_deg"}, std::pair{&r.beta_deg, "beta_deg"},
                           std::pair{&r.q_rel, "q_rel"}}) {
    PROBECAL_EXPORT_GET(s, Stats(rd, v, p, key));
    *slot = *s;
  }
  PROBECAL_EXPORT_GET(bins, rd.Member(v, p, "bins"));
  PROBECAL_EXPORT_GET(count, rd.StructCount(*bins, p + ".bins"));
  for (std::size_t k = 0; k < *count; ++k) {
    AngleBinStats b;
    PROBECAL_EXPORT_GET(ar, rd.Doubles(*bins, p + ".bins", "alpha_deg_range", 1, 2, k));
    PROBECAL_EXPORT_GET(br, rd.Doubles(*bins, p + ".bins", "beta_deg_range", 1, 2, k));
    b.alpha_lo_deg = ar->values[0];
    b.alpha_hi_deg = ar->values[1];
    b.beta_lo_deg = br->values[0];
    b.beta_hi_deg = br->values[1];
    for (auto [slot, key] : {std::pair{&b.alpha_deg, "alpha_deg"},
                             std::pair{&b.beta_deg, "beta_deg"}, std::pair{&b.q_rel, "q_rel"}}) {
      PROBECAL_EXPORT_GET(st, Stats(rd, *bins, p + ".bins", key, k));
      *slot = *st;
    }
    r.bins.push_back(b);
  }
  return r;
}

}  // namespace

Result<std::vector<FlaggedPoint>> Flagged(const mat::Reader& rd, matvar_t* v, const std::string& p,
                                          const std::string& source) {
  std::vector<FlaggedPoint> out;
  if (mat::Reader::IsEmpty(v)) return out;
  PROBECAL_EXPORT_GET(n, rd.StructCount(v, p));
  for (std::size_t i = 0; i < *n; ++i) {
    FlaggedPoint f;
    f.source = source;
    PROBECAL_EXPORT_GET(line, rd.Integer(v, p, "line", 0, kMaxCount, i));
    f.line = *line;
    for (auto [slot, key] :
         {std::pair{&f.alpha_deg, "alpha_deg"}, std::pair{&f.beta_deg, "beta_deg"},
          std::pair{&f.residual, "residual"}, std::pair{&f.score, "robust_sigma"}}) {
      PROBECAL_EXPORT_GET(x, rd.Number(v, p, key, i));
      *slot = *x;
    }
    PROBECAL_EXPORT_GET(quantity, rd.Text(v, p, "quantity", i));
    PROBECAL_EXPORT_GET(reason, rd.Text(v, p, "reason", i));
    f.quantity = std::move(*quantity);
    f.reason = std::move(*reason);
    out.push_back(std::move(f));
  }
  return out;
}

// The outlier pass's fields (issue 21); files written before it have none of them.
Status ReadOutlierFields(const mat::Reader& rd, matvar_t* reports, const std::string& rp,
                         std::size_t k, SpeedFitReport& r) {
  r.methods.fill(SurfaceMethod::kPolynomial);
  r.loo_rmse_poly.fill(kNotAvailable);
  r.loo_rmse_local.fill(kNotAvailable);
  r.validation_without_flagged = r.validation;
  if (Mat_VarGetStructFieldByName(reports, "methods", k) == nullptr) return {};
  const std::string at = Indexed(rp, k);
  PROBECAL_EXPORT_GET(text, rd.Text(reports, rp, "methods", k));
  auto methods = ParseMethods(*text);
  if (!methods) return rd.Fail(at + ".methods", methods.error().message);
  r.methods = *methods;
  for (auto [slot, key] : {std::pair{&r.loo_rmse_poly, "loo_rmse_poly"},
                           std::pair{&r.loo_rmse_local, "loo_rmse_local"}}) {
    PROBECAL_EXPORT_GET(m, rd.Doubles(reports, rp, key, 1, kSurfaceOutputCount, k));
    for (int j = 0; j < kSurfaceOutputCount; ++j) (*slot)[j] = m->values[j];
  }
  for (auto [list, key] : {std::pair{&r.flagged_fit, "flagged_fit_points"},
                           std::pair{&r.flagged_validation, "flagged_validation_points"}}) {
    PROBECAL_EXPORT_GET(v, rd.Member(reports, rp, key, k));
    PROBECAL_EXPORT_GET(points, Flagged(rd, *v, at + "." + key, r.source));
    *list = std::move(*points);
  }
  PROBECAL_EXPORT_GET(clean, rd.Member(reports, rp, "validation_without_flagged", k));
  PROBECAL_EXPORT_GET(v, Validation(rd, *clean, at + ".validation_without_flagged"));
  r.validation_without_flagged = std::move(*v);
  return {};
}

Status ReadReports(const mat::Reader& rd, matvar_t* top, const std::string& tp,
                   CalibrationDocument& d) {
  PROBECAL_EXPORT_GET(validation, rd.Member(top, tp, "validation"));
  if (!mat::Reader::IsEmpty(*validation)) {
    PROBECAL_EXPORT_GET(v, Validation(rd, *validation, tp + ".validation"));
    d.validation = std::move(*v);
  }
  const std::string rp = tp + ".speed_reports";
  PROBECAL_EXPORT_GET(reports, rd.Member(top, tp, "speed_reports"));
  PROBECAL_EXPORT_GET(n_reports, rd.StructCount(*reports, rp));
  for (std::size_t k = 0; k < *n_reports; ++k) {
    SpeedFitReport r;
    PROBECAL_EXPORT_GET(source, rd.Text(*reports, rp, "source", k));
    PROBECAL_EXPORT_GET(mach, rd.Number(*reports, rp, "mach_nominal", k));
    PROBECAL_EXPORT_GET(orders, rd.Doubles(*reports, rp, "orders", 1, kSurfaceOutputCount, k));
    r.source = *source;
    r.mach_nominal = *mach;
    for (int j = 0; j < kSurfaceOutputCount; ++j) {
      r.orders[j] = static_cast<int>(orders->values[j]);
      if (r.orders[j] != orders->values[j])
        return rd.Fail(Indexed(rp, k) + ".orders", "expected integers");
    }
    for (auto [slot, key] :
         {std::pair{&r.n_fit, "n_fit"}, std::pair{&r.n_validation, "n_validation"},
          std::pair{&r.low_denominator_fit_points, "low_denominator_fit_points"}}) {
      PROBECAL_EXPORT_GET(v, rd.Integer(*reports, rp, key, 0, kMaxCount, k));
      *slot = static_cast<std::size_t>(*v);
    }
    PROBECAL_EXPORT_GET(val, rd.Member(*reports, rp, "validation", k));
    PROBECAL_EXPORT_GET(v, Validation(rd, *val, Indexed(rp, k) + ".validation"));
    r.validation = std::move(*v);
    PROBECAL_EXPORT_TRY(ReadOutlierFields(rd, *reports, rp, k, r));
    d.speed_reports.push_back(std::move(r));
  }
  PROBECAL_EXPORT_GET(warnings, rd.Member(top, tp, "warnings"));
  if (!mat::Reader::IsEmpty(*warnings)) {
    if ((*warnings)->class_type != MAT_C_CELL) return rd.Fail(tp + ".warnings", "expected a cell");
    const std::size_t n = mat::Reader::Elements(*warnings);
    for (std::size_t k = 0; k < n; ++k) {
      matvar_t* cell = Mat_VarGetCell(*warnings, static_cast<int>(k));
      if (!cell) return rd.Fail(Indexed(tp + ".warnings", k), "missing cell");
      PROBECAL_EXPORT_GET(text, rd.TextOf(cell, tp + ".warnings{" + std::to_string(k + 1) + "}"));
      d.warnings.push_back(std::move(*text));
    }
  }
  const std::string pp = tp + ".provenance";
  PROBECAL_EXPORT_GET(prov, rd.Member(top, tp, "provenance"));
  PROBECAL_EXPORT_GET(software, rd.Text(*prov, pp, "software"));
  PROBECAL_EXPORT_GET(created, rd.Text(*prov, pp, "created_utc"));
  PROBECAL_EXPORT_GET(command, rd.Text(*prov, pp, "command"));
  d.provenance.software = *software;
  d.provenance.created_utc = *created;
  d.provenance.command = *command;
  PROBECAL_EXPORT_GET(sources, rd.Member(*prov, pp, "sources"));
  PROBECAL_EXPORT_GET(n_sources, rd.StructCount(*sources, pp + ".sources"));
  for (std::size_t k = 0; k < *n_sources; ++k) {
    PROBECAL_EXPORT_GET(path, rd.Text(*sources, pp + ".sources", "path", k));
    PROBECAL_EXPORT_GET(sha, rd.Text(*sources, pp + ".sources", "sha256", k));
    PROBECAL_EXPORT_GET(bytes, rd.Integer(*sources, pp + ".sources", "bytes", 0, kMaxCount, k));
    d.provenance.sources.push_back({*path, *sha, static_cast<std::uint64_t>(*bytes)});
  }
  // Optional (files written before it existed have no field).
  if (Mat_VarGetStructFieldByName(top, "uncertainty", 0) != nullptr) {
    const std::string up = tp + ".uncertainty";
    PROBECAL_EXPORT_GET(uv, rd.Member(top, tp, "uncertainty"));
    if (!mat::Reader::IsEmpty(*uv)) {
      UncertaintyMap u;
      PROBECAL_EXPORT_GET(draws, rd.Integer(*uv, up, "draws", 1, kMaxCount));
      PROBECAL_EXPORT_GET(seed, rd.Number(*uv, up, "seed"));
      PROBECAL_EXPORT_GET(sigma, rd.Number(*uv, up, "transducer_sigma_pa"));
      PROBECAL_EXPORT_GET(points, rd.Doubles(*uv, up, "points", -1, 5));
      PROBECAL_EXPORT_GET(median, rd.Doubles(*uv, up, "median", 1, 3));
      PROBECAL_EXPORT_GET(max, rd.Doubles(*uv, up, "max", 1, 3));
      u.draws = static_cast<int>(*draws);
      u.seed = static_cast<std::uint64_t>(*seed);
      u.transducer_sigma_pa = *sigma;
      for (std::size_t i = 0; i < points->rows; ++i) {
        const auto& m = *points;
        u.points.push_back({m(i, 0), m(i, 1), m(i, 2), m(i, 3), m(i, 4)});
      }
      u.median_sigma_alpha_deg = (*median)(0, 0);
      u.median_sigma_beta_deg = (*median)(0, 1);
      u.median_sigma_speed_rel = (*median)(0, 2);
      u.max_sigma_alpha_deg = (*max)(0, 0);
      u.max_sigma_beta_deg = (*max)(0, 1);
      u.max_sigma_speed_rel = (*max)(0, 2);
      d.uncertainty = std::move(u);
    }
  }
  return {};
}

}  // namespace probecal::calibration::mat_read
