// Reading the calibration CSV: the format line, every section in its fixed order, each row
// checked against the layout (indices, names, exponents, counts); errors name file and line.
// The validation tables are read in calibration_csv_read_reports.cpp.
#include <limits>
#include <map>
#include <memory>

#include "../calibration_file_format.hpp"
#include "calibration_csv_layout.hpp"
#include "calibration_csv_read.hpp"
#include "csv_table.hpp"
#include "export_common.hpp"
#include "probecal/calibration/calibration_csv.hpp"
#include "probecal/core/file_io.hpp"

namespace probecal::calibration {
namespace {

namespace L = csv_layout;
using csv::Row;
using csv::Table;

constexpr std::int64_t kMaxCount = 100'000'000;

std::string Index(std::size_t k) { return std::to_string(k + 1); }

struct Metadata {
  std::map<std::string_view, const Row*> rows;
  const Row& operator[](std::string_view key) const { return *rows.at(key); }
};

Result<Metadata> ReadMetadata(const std::string& src, const Table& t) {
  Metadata m;
  for (const Row& r : t.rows) {
    const auto* key = std::ranges::find(L::kMetadataKeys, r.Text(0));
    if (key == L::kMetadataKeys.end()) return r.FailColumn(0, "unknown key '" + r.Text(0) + "'");
    if (!m.rows.emplace(*key, &r).second) return r.FailColumn(0, "'" + r.Text(0) + "' repeated");
  }
  for (std::string_view key : L::kMetadataKeys) {
    if (!m.rows.contains(key)) {
      return MakeParseError(src, t.line, "[metadata] has no key '" + std::string(key) + "'");
    }
  }
  return m;
}

Result<int> Int(const Row& r, std::size_t column, std::int64_t lo, std::int64_t hi) {
  PROBECAL_EXPORT_GET(v, r.Integer(column, lo, hi));
  return static_cast<int>(*v);
}

Status ReadProbe(const Metadata& m, ProbeCalibration& c) {
  ProbeDescription& p = c.probe;
  p.serial = m["probe.serial"].Text(1);
  p.model = m["probe.model"].Text(1);
  p.port_numbering = m["probe.port_numbering"].Text(1);
  p.notes = m["probe.notes"].Text(1);
  PROBECAL_EXPORT_GET(holes, Int(m["probe.holes"], 1, 1, 64));
  p.hole_count = *holes;
  for (auto [slot, key] :
       {std::pair{&p.ports.centre, "probe.ports.centre"},
        std::pair{&p.ports.right, "probe.ports.right"},
        std::pair{&p.ports.left, "probe.ports.left"}, std::pair{&p.ports.down, "probe.ports.down"},
        std::pair{&p.ports.up, "probe.ports.up"}}) {
    PROBECAL_EXPORT_GET(v, Int(m[key], 1, 1, 64));
    *slot = *v;
  }
  if (const Row& r = m["probe.ports.body_static"]; !r.Text(1).empty()) {
    PROBECAL_EXPORT_GET(v, Int(r, 1, 1, 64));
    p.ports.body_static = *v;
  }
  const Row& shape_row = m["probe.tip.shape"];
  auto shape = ParseTipShape(shape_row.Text(1));
  if (!shape) return shape_row.FailColumn(1, shape.error().message);
  p.tip.shape = *shape;
  for (auto [slot, key] : {std::pair{&p.tip.diameter_m, "probe.tip.diameter_m"},
                           std::pair{&p.tip.cone_half_angle_deg, "probe.tip.cone_half_angle_deg"},
                           std::pair{&p.tip.hole_angle_deg, "probe.tip.hole_angle_deg"}}) {
    PROBECAL_EXPORT_GET(v, m[key].OptionalNumber(1));
    *slot = *v;
  }
  const Row& def_row = m["coefficients"];
  auto def = ParseCoefficientDefinition(def_row.Text(1));
  if (!def) return def_row.FailColumn(1, def.error().message);
  c.coefficients = *def;
  PROBECAL_EXPORT_GET(frac, m["min_denominator_fraction"].Number(1));
  PROBECAL_EXPORT_GET(margin, m["cone_margin_deg"].Number(1));
  c.min_denominator_fraction = *frac;
  c.cone_margin_deg = *margin;
  const Row& var_row = m["speed_variable"];
  auto var = ParseSpeedVariable(var_row.Text(1));
  if (!var) return var_row.FailColumn(1, var.error().message);
  c.speed_variable = *var;
  return {};
}

Result<InputScaling> Scaling(const Row& r, std::size_t first) {
  InputScaling s;
  PROBECAL_EXPORT_GET(cx, r.Number(first));
  PROBECAL_EXPORT_GET(cy, r.Number(first + 1));
  PROBECAL_EXPORT_GET(hx, r.Number(first + 2));
  PROBECAL_EXPORT_GET(hy, r.Number(first + 3));
  s.centre = {*cx, *cy};
  s.half_range = {*hx, *hy};
  return s;
}

Result<SpeedCalibration> ReadSpeedRow(const Row& r, std::size_t k) {
  SpeedCalibration s;
  PROBECAL_EXPORT_TRY(r.Expect(0, Index(k)));
  auto methods = ParseMethods(r.Text(1));
  if (!methods) return r.FailColumn(1, methods.error().message);
  s.methods = *methods;
  PROBECAL_EXPORT_GET(cone, r.Number(2));
  PROBECAL_EXPORT_GET(n_fit, Int(r, 3, 0, kMaxCount));
  s.max_cone_deg = *cone;
  s.n_fit = *n_fit;
  FlowConditions& f = s.conditions;
  double* slots[] = {
      &f.mach,          &f.mach_nominal,          &f.dynamic_pressure_pa, &f.static_pressure_pa,
      &f.temperature_k, &f.relative_humidity_pct, &f.density_kg_m3,       &f.speed_m_s,
      &f.reynolds};
  for (std::size_t j = 0; j < std::size(slots); ++j) {
    PROBECAL_EXPORT_GET(v, r.Number(4 + j));
    *slots[j] = *v;
  }
  return s;
}

Status ReadPolynomial(const std::string& src, std::size_t k, Table& surfaces, Table& coefs,
                      Table& cv, SpeedCalibration& s) {
  const std::string speed = Index(k);
  for (int j = 0; j < kSurfaceOutputCount; ++j) {
    const std::string out(OutputName(j));
    PROBECAL_EXPORT_GET(r, surfaces.Take(src, "speed " + speed + " " + out));
    const Row& row = **r;
    PROBECAL_EXPORT_TRY(row.Expect(0, speed));
    PROBECAL_EXPORT_TRY(row.Expect(1, out));
    PROBECAL_EXPORT_TRY(row.Expect(2, file_format::kBasis));
    PROBECAL_EXPORT_GET(order, Int(row, 3, 0, kMaxSurfaceOrder));
    PROBECAL_EXPORT_TRY(row.Integer(4, TermCount(*order), TermCount(*order)));
    PROBECAL_EXPORT_GET(scaling, Scaling(row, 5));
    PolynomialSurface& p = s.surfaces[j];
    p.order = *order;
    p.scaling = *scaling;
    const auto terms = export_format::TermExponents(p.order);
    for (std::size_t t = 0; t < terms.size(); ++t) {
      PROBECAL_EXPORT_GET(
          c, coefs.Take(src, "speed " + speed + " " + out + " term " + std::to_string(t)));
      const Row& cr = **c;
      PROBECAL_EXPORT_TRY(cr.Expect(0, speed));
      PROBECAL_EXPORT_TRY(cr.Expect(1, out));
      PROBECAL_EXPORT_TRY(cr.Expect(2, std::to_string(t)));
      PROBECAL_EXPORT_TRY(cr.Expect(3, std::to_string(terms[t].first)));
      PROBECAL_EXPORT_TRY(cr.Expect(4, std::to_string(terms[t].second)));
      PROBECAL_EXPORT_GET(value, cr.Number(5));
      p.coefficients.push_back(*value);
    }
    if (auto ok = p.Validate(); !ok) return row.Fail(out + ": " + ok.error().message);
  }
  // Cross-validation rows of this speed, consecutive orders (none when the order was fixed).
  std::vector<std::array<double, kSurfaceOutputCount>> rmse;
  while (cv.Peek() && cv.Peek()->Text(0) == speed) {
    const Row& row = cv.rows[cv.next++];
    PROBECAL_EXPORT_GET(order, Int(row, 1, 0, kMaxSurfaceOrder));
    if (rmse.empty()) s.cv_min_order = *order;
    if (*order != s.cv_min_order + static_cast<int>(rmse.size())) {
      return row.FailColumn(1, "orders of one speed must be consecutive");
    }
    std::array<double, kSurfaceOutputCount> values{};
    for (int j = 0; j < kSurfaceOutputCount; ++j) {
      PROBECAL_EXPORT_GET(v, row.Number(2 + static_cast<std::size_t>(j)));
      values[j] = *v;
    }
    rmse.push_back(values);
  }
  s.cv_rmse.resize(static_cast<Eigen::Index>(rmse.size()), rmse.empty() ? 0 : kSurfaceOutputCount);
  for (std::size_t r = 0; r < rmse.size(); ++r) {
    for (int j = 0; j < kSurfaceOutputCount; ++j)
      s.cv_rmse(static_cast<Eigen::Index>(r), j) = rmse[r][j];
  }
  return {};
}

Status ReadLocal(const std::string& src, std::size_t k, Table& local, Table& settings,
                 Table& points, SpeedCalibration& s) {
  const std::string speed = Index(k);
  PROBECAL_EXPORT_GET(lr, local.Take(src, "speed " + speed));
  const Row& head = **lr;
  PROBECAL_EXPORT_TRY(head.Expect(0, speed));
  PROBECAL_EXPORT_GET(n, head.Integer(1, 1, kMaxCount));
  PROBECAL_EXPORT_GET(scaling, Scaling(head, 2));
  std::vector<LocalFitSetting> fit_settings;
  std::vector<double> loo;
  for (int j = 0; j < kSurfaceOutputCount; ++j) {
    const std::string out(OutputName(j));
    PROBECAL_EXPORT_GET(r, settings.Take(src, "speed " + speed + " " + out));
    const Row& row = **r;
    PROBECAL_EXPORT_TRY(row.Expect(0, speed));
    PROBECAL_EXPORT_TRY(row.Expect(1, out));
    PROBECAL_EXPORT_GET(nb, Int(row, 2, 1, kMaxCount));
    PROBECAL_EXPORT_GET(degree, Int(row, 3, 1, 3));
    PROBECAL_EXPORT_GET(rmse, row.OptionalNumber(4));
    fit_settings.push_back({*nb, *degree});
    if (*rmse) loo.push_back(**rmse);
    if (loo.size() != (*rmse ? static_cast<std::size_t>(j + 1) : 0U)) {
      return row.FailColumn(4, "give loo_rmse for every output of a speed or for none");
    }
  }
  const auto count = static_cast<std::size_t>(*n);
  std::vector<double> x(count), y(count);
  Eigen::MatrixXd values(static_cast<Eigen::Index>(count), kSurfaceOutputCount);
  for (std::size_t i = 0; i < count; ++i) {
    PROBECAL_EXPORT_GET(r, points.Take(src, "speed " + speed + " point " + Index(i)));
    const Row& row = **r;
    PROBECAL_EXPORT_TRY(row.Expect(0, speed));
    PROBECAL_EXPORT_TRY(row.Expect(1, Index(i)));
    double v[2 + kSurfaceOutputCount];
    for (std::size_t c = 0; c < std::size(v); ++c) {
      PROBECAL_EXPORT_GET(number, row.Number(2 + c));
      v[c] = *number;
    }
    x[i] = v[0];
    y[i] = v[1];
    for (int j = 0; j < kSurfaceOutputCount; ++j) {
      values(static_cast<Eigen::Index>(i), j) = v[2 + j];
    }
  }
  auto built = LocalSurface::FromPoints(std::move(x), std::move(y), std::move(values), *scaling,
                                        std::move(fit_settings), std::move(loo));
  if (!built) return head.Fail(built.error().message);
  s.local = std::make_shared<const LocalSurface>(std::move(*built));
  return {};
}

}  // namespace

Result<CalibrationDocument> ParseCalibrationCsv(std::string_view bytes, std::string_view source) {
  const std::string src(source);
  PROBECAL_EXPORT_GET(records, csv::SplitRecords(bytes, src));
  csv::Reader rd(std::move(*records), src);
  const csv::Record* first = rd.Peek();
  if (!first || first->line != 1 || first->fields.size() != 2 || first->fields[0] != L::kFormat) {
    return MakeParseError(src, 1,
                          "not a probecal calibration CSV (line 1 must read '" +
                              std::string(L::kFormat) + "," + std::string(L::kFormatVersion) +
                              "')");
  }
  if (first->fields[1] != L::kFormatVersion) {
    return MakeParseError(src, 1,
                          "format version '" + first->fields[1] +
                              "' is not supported (this build reads version " +
                              std::string(L::kFormatVersion) + ")");
  }
  rd.Advance();
  PROBECAL_EXPORT_GET(meta_table, rd.Section("metadata", L::kMetadata));
  PROBECAL_EXPORT_GET(speeds, rd.Section("speeds", L::kSpeeds));
  PROBECAL_EXPORT_GET(surfaces, rd.Section("poly_surfaces", L::kPolySurfaces));
  PROBECAL_EXPORT_GET(coefs, rd.Section("poly_coefficients", L::kPolyCoefficients));
  PROBECAL_EXPORT_GET(cv, rd.Section("cross_validation", L::kCrossValidation));
  PROBECAL_EXPORT_GET(local, rd.Section("local", L::kLocal));
  PROBECAL_EXPORT_GET(settings, rd.Section("local_settings", L::kLocalSettings));
  PROBECAL_EXPORT_GET(points, rd.Section("local_points", L::kLocalPoints));
  csv_read::ReportTables reports;
  PROBECAL_EXPORT_TRY(csv_read::ReadReportSections(rd, reports));
  std::optional<UncertaintyMap> uncertainty;
  if (const csv::Record* next = rd.Peek();
      next != nullptr && next->fields.size() == 1 && next->fields[0] == "[uncertainty_settings]") {
    PROBECAL_EXPORT_GET(settings_table,
                        rd.Section("uncertainty_settings", L::kUncertaintySettings));
    PROBECAL_EXPORT_GET(rows, rd.Section("uncertainty", L::kUncertainty));
    UncertaintyMap u;
    for (const csv::Row& r : settings_table->rows) {
      const std::string& key = r.Text(0);
      if (key == "method") {
        if (r.Text(1) != "monte-carlo") return r.FailColumn(1, "expected monte-carlo");
      } else if (key == "draws") {
        PROBECAL_EXPORT_GET(v, r.Integer(1, 1, 1'000'000));
        u.draws = static_cast<int>(*v);
      } else if (key == "seed") {
        PROBECAL_EXPORT_GET(v, r.Integer(1, 0, std::numeric_limits<std::int64_t>::max()));
        u.seed = static_cast<std::uint64_t>(*v);
      } else if (key == "transducer_sigma_pa") {
        PROBECAL_EXPORT_GET(v, r.Number(1));
        u.transducer_sigma_pa = *v;
      } else {
        return r.FailColumn(0, "unknown key");
      }
    }
    for (const csv::Row& r : rows->rows) {
      double v[5];
      for (std::size_t c = 0; c < 5; ++c) {
        PROBECAL_EXPORT_GET(x, r.Number(c + 1));
        v[c] = *x;
      }
      u.points.push_back({v[0], v[1], v[2], v[3], v[4]});
    }
    SummariseUncertainty(u);
    uncertainty = std::move(u);
  }
  PROBECAL_EXPORT_TRY(rd.End());

  PROBECAL_EXPORT_GET(meta, ReadMetadata(src, *meta_table));
  CalibrationDocument d;
  ProbeCalibration& c = d.calibration;
  PROBECAL_EXPORT_TRY(ReadProbe(*meta, c));
  PROBECAL_EXPORT_GET(n_speeds, (*meta)["speeds"].Integer(1, 1, 10'000));
  if (static_cast<std::int64_t>(speeds->rows.size()) != *n_speeds) {
    return MakeParseError(src, speeds->line,
                          "[speeds] has " + std::to_string(speeds->rows.size()) +
                              " rows, metadata says " + std::to_string(*n_speeds));
  }
  for (std::size_t k = 0; k < speeds->rows.size(); ++k) {
    PROBECAL_EXPORT_GET(s, ReadSpeedRow(speeds->rows[k], k));
    if (s->UsesPolynomials()) {
      PROBECAL_EXPORT_TRY(ReadPolynomial(src, k, *surfaces, *coefs, *cv, *s));
    }
    if (s->UsesLocal()) {
      PROBECAL_EXPORT_TRY(ReadLocal(src, k, *local, *settings, *points, *s));
    }
    c.speeds.push_back(std::move(*s));
  }
  for (const Table* t : {&*surfaces, &*coefs, &*cv, &*local, &*settings, &*points}) {
    PROBECAL_EXPORT_TRY(t->Done());
  }
  if (auto ok = c.Validate(); !ok) {
    return MakeParseError(src, speeds->line, "calibration: " + ok.error().message);
  }
  PROBECAL_EXPORT_TRY(
      csv_read::AssembleReports(src, (*meta)["speed_reports"], (*meta)["validation"], reports, d));
  d.provenance.software = (*meta)["provenance.software"].Text(1);
  d.provenance.created_utc = (*meta)["provenance.created_utc"].Text(1);
  d.provenance.command = (*meta)["provenance.command"].Text(1);
  d.uncertainty = std::move(uncertainty);
  return d;
}

Result<CalibrationDocument> ReadCalibrationCsvFile(const std::filesystem::path& path) {
  PROBECAL_EXPORT_GET(bytes, ReadFileBytes(path));
  return ParseCalibrationCsv(*bytes, path.string());
}

}  // namespace probecal::calibration
