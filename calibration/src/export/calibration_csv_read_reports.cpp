// Reading the report sections of the calibration CSV: speed reports, validation statistics
// (three rows per scope, one per quantity), per-bin statistics, warnings and source files.
#include <limits>

#include "calibration_csv_layout.hpp"
#include "calibration_csv_read.hpp"
#include "export_common.hpp"

namespace probecal::calibration::csv_read {
namespace {

namespace L = csv_layout;
using csv::Row;
using csv::Table;
using export_format::kQuantities;

constexpr std::int64_t kMaxCount = std::numeric_limits<std::int64_t>::max();

std::string Index(std::size_t k) { return std::to_string(k + 1); }

// n, invalid, rmse, max, p95, bias from column `first` on.
Result<ErrorStats> Stats(const Row& r, std::size_t first) {
  ErrorStats s;
  PROBECAL_EXPORT_GET(n, r.Integer(first, 0, kMaxCount));
  PROBECAL_EXPORT_GET(invalid, r.Integer(first + 1, 0, kMaxCount));
  PROBECAL_EXPORT_GET(rmse, r.Number(first + 2));
  PROBECAL_EXPORT_GET(mx, r.Number(first + 3));
  PROBECAL_EXPORT_GET(p95, r.Number(first + 4));
  PROBECAL_EXPORT_GET(bias, r.Number(first + 5));
  s.n = static_cast<std::size_t>(*n);
  s.invalid = static_cast<std::size_t>(*invalid);
  s.rmse = *rmse;
  s.max_abs = *mx;
  s.p95_abs = *p95;
  s.bias = *bias;
  return s;
}

// The pooled statistics of one scope: rows alpha_deg, beta_deg, q_rel.
Status ReadScope(const std::string& src, const std::string& scope, Table& t, ValidationReport& v) {
  ErrorStats* slots[] = {&v.alpha_deg, &v.beta_deg, &v.q_rel};
  for (std::size_t q = 0; q < kQuantities.size(); ++q) {
    PROBECAL_EXPORT_GET(r, t.Take(src, "scope " + scope + " " + std::string(kQuantities[q])));
    const Row& row = **r;
    PROBECAL_EXPORT_TRY(row.Expect(0, scope));
    PROBECAL_EXPORT_TRY(row.Expect(1, kQuantities[q]));
    if (q == 0) {
      PROBECAL_EXPORT_GET(n, row.Integer(2, 0, kMaxCount));
      PROBECAL_EXPORT_GET(width, row.Number(3));
      v.n_points = static_cast<std::size_t>(*n);
      v.bin_width_deg = *width;
    } else {
      const Row& head = t.rows[t.next - 1 - q];
      PROBECAL_EXPORT_TRY(row.Expect(2, head.Text(2)));
      PROBECAL_EXPORT_TRY(row.Expect(3, head.Text(3)));
    }
    PROBECAL_EXPORT_GET(s, Stats(row, 4));
    *slots[q] = *s;
  }
  return {};
}

// The bins of one scope: three rows per bin, bins numbered from 1.
Status ReadBins(const std::string& scope, Table& t, ValidationReport& v) {
  while (t.Peek() && t.Peek()->Text(0) == scope) {
    AngleBinStats b;
    ErrorStats* slots[] = {&b.alpha_deg, &b.beta_deg, &b.q_rel};
    const std::string bin = Index(v.bins.size());
    for (std::size_t q = 0; q < kQuantities.size(); ++q) {
      const Row* r = t.Peek();
      if (!r || r->Text(0) != scope) {
        return t.rows[t.next - 1].Fail("bin " + bin + " of scope " + scope +
                                       " needs rows alpha_deg, beta_deg, q_rel");
      }
      ++t.next;
      PROBECAL_EXPORT_TRY(r->Expect(1, bin));
      PROBECAL_EXPORT_TRY(r->Expect(6, kQuantities[q]));
      double range[4];
      for (std::size_t c = 0; c < 4; ++c) {
        PROBECAL_EXPORT_GET(x, r->Number(2 + c));
        range[c] = *x;
      }
      if (q == 0) {
        b.alpha_lo_deg = range[0];
        b.alpha_hi_deg = range[1];
        b.beta_lo_deg = range[2];
        b.beta_hi_deg = range[3];
      } else if (range[0] != b.alpha_lo_deg || range[1] != b.alpha_hi_deg ||
                 range[2] != b.beta_lo_deg || range[3] != b.beta_hi_deg) {
        return r->Fail("the ranges of one bin differ between its rows");
      }
      PROBECAL_EXPORT_GET(s, Stats(*r, 7));
      *slots[q] = *s;
    }
    v.bins.push_back(b);
  }
  return {};
}

}  // namespace

Status ReadReportSections(csv::Reader& rd, ReportTables& t) {
  PROBECAL_EXPORT_GET(reports, rd.Section("speed_reports", L::kSpeedReports));
  PROBECAL_EXPORT_GET(validation, rd.Section("validation", L::kValidation));
  PROBECAL_EXPORT_GET(bins, rd.Section("validation_bins", L::kValidationBins));
  PROBECAL_EXPORT_GET(warnings, rd.Section("warnings", L::kWarnings));
  PROBECAL_EXPORT_GET(sources, rd.Section("sources", L::kSources));
  t = {std::move(*reports), std::move(*validation), std::move(*bins), std::move(*warnings),
       std::move(*sources)};
  auto next_is = [&](const char* name) {
    const csv::Record* next = rd.Peek();
    return next != nullptr && next->fields.size() == 1 && next->fields[0] == name;
  };
  if (next_is("[report_methods]")) {
    PROBECAL_EXPORT_GET(methods, rd.Section("report_methods", L::kReportMethods));
    t.methods = std::move(*methods);
  }
  if (next_is("[flagged_points]")) {
    PROBECAL_EXPORT_GET(flagged, rd.Section("flagged_points", L::kFlaggedPoints));
    t.flagged = std::move(*flagged);
  }
  return {};
}

namespace {

// Per speed report and output: the method and both leave-one-out RMSE (four rows per report).
Status ReadMethods(const std::string& src, csv::Table& t, CalibrationDocument& d) {
  for (std::size_t k = 0; k < d.speed_reports.size(); ++k) {
    SpeedFitReport& r = d.speed_reports[k];
    for (int j = 0; j < kSurfaceOutputCount; ++j) {
      PROBECAL_EXPORT_GET(taken,
                          t.Take(src, "report " + Index(k) + " " + std::string(OutputName(j))));
      const Row* row = *taken;
      PROBECAL_EXPORT_TRY(row->Expect(0, Index(k)));
      PROBECAL_EXPORT_TRY(row->Expect(1, std::string(OutputName(j))));
      auto m = ParseSurfaceMethod(row->Text(2));
      if (!m || *m == SurfaceMethod::kAuto) return row->FailColumn(2, "expected poly or local");
      r.methods[j] = *m;
      PROBECAL_EXPORT_GET(poly, row->OptionalNumber(3));
      PROBECAL_EXPORT_GET(local, row->OptionalNumber(4));
      r.loo_rmse_poly[j] = poly->value_or(kNotAvailable);
      r.loo_rmse_local[j] = local->value_or(kNotAvailable);
    }
  }
  return t.Done();
}

Status ReadFlagged(csv::Table& t, CalibrationDocument& d) {
  for (const Row& row : t.rows) {
    PROBECAL_EXPORT_GET(k, row.Integer(0, 1, static_cast<std::int64_t>(d.speed_reports.size())));
    SpeedFitReport& r = d.speed_reports[static_cast<std::size_t>(*k - 1)];
    const std::string& set = row.Text(1);
    if (set != "fit" && set != "validation") return row.FailColumn(1, "expected fit or validation");
    FlaggedPoint p;
    p.source = r.source;
    PROBECAL_EXPORT_GET(line, row.Integer(2, 0, kMaxCount));
    p.line = *line;
    double* numbers[] = {&p.alpha_deg, &p.beta_deg};
    for (std::size_t c = 0; c < 2; ++c) {
      PROBECAL_EXPORT_GET(v, row.Number(3 + c));
      *numbers[c] = *v;
    }
    p.quantity = row.Text(5);
    PROBECAL_EXPORT_GET(residual, row.OptionalNumber(6));
    PROBECAL_EXPORT_GET(score, row.OptionalNumber(7));
    p.residual = residual->value_or(kNotAvailable);
    p.score = score->value_or(kNotAvailable);
    p.reason = row.Text(8);
    (set == "fit" ? r.flagged_fit : r.flagged_validation).push_back(std::move(p));
  }
  t.next = t.rows.size();
  return {};
}

}  // namespace

Status AssembleReports(const std::string& src, const Row& n_reports, const Row& has_validation,
                       ReportTables& t, CalibrationDocument& d) {
  PROBECAL_EXPORT_GET(n, n_reports.Integer(1, 0, 10'000));
  if (has_validation.Text(1) != "yes" && has_validation.Text(1) != "no") {
    return has_validation.FailColumn(1, "expected 'yes' or 'no'");
  }
  if (static_cast<std::int64_t>(t.speed_reports.rows.size()) != *n) {
    return MakeParseError(src, t.speed_reports.line,
                          "[speed_reports] has " + std::to_string(t.speed_reports.rows.size()) +
                              " rows, metadata says " + std::to_string(*n));
  }
  for (std::size_t k = 0; k < t.speed_reports.rows.size(); ++k) {
    const Row& r = t.speed_reports.rows[k];
    SpeedFitReport rep;
    PROBECAL_EXPORT_TRY(r.Expect(0, Index(k)));
    rep.source = r.Text(1);
    PROBECAL_EXPORT_GET(mach, r.Number(2));
    rep.mach_nominal = *mach;
    for (int j = 0; j < kSurfaceOutputCount; ++j) {
      PROBECAL_EXPORT_GET(o, r.Integer(3 + static_cast<std::size_t>(j), 0, kMaxSurfaceOrder));
      rep.orders[j] = static_cast<int>(*o);
    }
    std::size_t* counts[] = {&rep.n_fit, &rep.n_validation, &rep.low_denominator_fit_points};
    for (std::size_t c = 0; c < std::size(counts); ++c) {
      PROBECAL_EXPORT_GET(v, r.Integer(7 + c, 0, kMaxCount));
      *counts[c] = static_cast<std::size_t>(*v);
    }
    d.speed_reports.push_back(std::move(rep));
  }
  t.speed_reports.next = t.speed_reports.rows.size();
  // Scopes in file order: "all" when the document has a pooled report, then each speed report.
  if (has_validation.Text(1) == "yes") {
    d.validation.emplace();
    PROBECAL_EXPORT_TRY(ReadScope(src, "all", t.validation, *d.validation));
    PROBECAL_EXPORT_TRY(ReadBins("all", t.bins, *d.validation));
  }
  for (std::size_t k = 0; k < d.speed_reports.size(); ++k) {
    ValidationReport& v = d.speed_reports[k].validation;
    PROBECAL_EXPORT_TRY(ReadScope(src, Index(k), t.validation, v));
    PROBECAL_EXPORT_TRY(ReadBins(Index(k), t.bins, v));
  }
  for (std::size_t k = 0; k < d.speed_reports.size(); ++k) {
    SpeedFitReport& r = d.speed_reports[k];
    r.validation_without_flagged = r.validation;
    const std::string clean = Index(k) + " clean";
    if (!t.validation.Peek() || t.validation.Peek()->Text(0) != clean) continue;
    r.validation_without_flagged = {};
    PROBECAL_EXPORT_TRY(ReadScope(src, clean, t.validation, r.validation_without_flagged));
    PROBECAL_EXPORT_TRY(ReadBins(clean, t.bins, r.validation_without_flagged));
  }
  for (SpeedFitReport& r : d.speed_reports) {
    r.methods.fill(SurfaceMethod::kPolynomial);
    r.loo_rmse_poly.fill(kNotAvailable);
    r.loo_rmse_local.fill(kNotAvailable);
  }
  if (t.methods) PROBECAL_EXPORT_TRY(ReadMethods(src, *t.methods, d));
  if (t.flagged) PROBECAL_EXPORT_TRY(ReadFlagged(*t.flagged, d));
  for (std::size_t k = 0; k < t.warnings.rows.size(); ++k) {
    const Row& r = t.warnings.rows[k];
    PROBECAL_EXPORT_TRY(r.Expect(0, Index(k)));
    d.warnings.push_back(r.Text(1));
  }
  t.warnings.next = t.warnings.rows.size();
  for (std::size_t k = 0; k < t.sources.rows.size(); ++k) {
    const Row& r = t.sources.rows[k];
    PROBECAL_EXPORT_TRY(r.Expect(0, Index(k)));
    PROBECAL_EXPORT_GET(bytes, r.Integer(3, 0, kMaxCount));
    d.provenance.sources.push_back({r.Text(1), r.Text(2), static_cast<std::uint64_t>(*bytes)});
  }
  t.sources.next = t.sources.rows.size();
  PROBECAL_EXPORT_TRY(t.validation.Done());
  PROBECAL_EXPORT_TRY(t.bins.Done());
  return {};
}

}  // namespace probecal::calibration::csv_read
