// Reading the calibration file: every member checked, errors name the file and the JSON path.
#include <limits>
#include <memory>

#include "calibration_file_format.hpp"
#include "probecal/calibration/calibration_file.hpp"
#include "probecal/core/file_io.hpp"
#include "probecal/core/json_reader.hpp"
#include "report_json.hpp"

namespace probecal::calibration {
namespace {

using file_format::kBasis;
using json_support::Reader;
using nlohmann::json;

Result<std::optional<double>> OptionalNumber(const Reader& rd, const json& obj,
                                             const std::string& path, const char* key) {
  if (!obj.contains(key) || obj[key].is_null()) return std::optional<double>{};
  auto v = rd.Number(obj, path, key);
  if (!v) return std::unexpected(v.error());
  return std::optional<double>(*v);
}

Result<ProbeDescription> ProbeFromJson(const Reader& rd, const json& j) {
  if (auto known = rd.OnlyKnown(
          j, "probe", {"serial", "model", "holes", "port_numbering", "ports", "tip", "notes"});
      !known)
    return std::unexpected(known.error());
  ProbeDescription p;
  auto serial = rd.String(j, "probe", "serial");
  auto holes = rd.Integer(j, "probe", "holes");
  auto ports = rd.Member(j, "probe", "ports");
  if (!serial) return std::unexpected(serial.error());
  if (!holes) return std::unexpected(holes.error());
  if (!ports) return std::unexpected(ports.error());
  p.serial = *serial;
  p.hole_count = *holes;
  p.model = rd.OptionalString(j, "model");
  p.port_numbering = rd.OptionalString(j, "port_numbering");
  p.notes = rd.OptionalString(j, "notes");
  for (auto [slot, key] : {std::pair{&p.ports.centre, "centre"}, std::pair{&p.ports.right, "right"},
                           std::pair{&p.ports.left, "left"}, std::pair{&p.ports.down, "down"},
                           std::pair{&p.ports.up, "up"}}) {
    auto v = rd.Integer(**ports, "probe.ports", key);
    if (!v) return std::unexpected(v.error());
    *slot = *v;
  }
  if ((*ports)->contains("body_static") && !(**ports)["body_static"].is_null()) {
    auto v = rd.Integer(**ports, "probe.ports", "body_static");
    if (!v) return std::unexpected(v.error());
    p.ports.body_static = *v;
  }
  if (j.contains("tip")) {
    const json& t = j["tip"];
    if (auto shape = ParseTipShape(
            rd.OptionalString(t, "shape").empty() ? "unknown" : rd.OptionalString(t, "shape"))) {
      p.tip.shape = *shape;
    } else {
      return rd.Fail("probe.tip.shape", shape.error().message);
    }
    for (auto [slot, key] : {std::pair{&p.tip.diameter_m, "diameter_m"},
                             std::pair{&p.tip.cone_half_angle_deg, "cone_half_angle_deg"},
                             std::pair{&p.tip.hole_angle_deg, "hole_angle_deg"}}) {
      auto v = OptionalNumber(rd, t, "probe.tip", key);
      if (!v) return std::unexpected(v.error());
      *slot = *v;
    }
  }
  return p;
}

Result<FlowConditions> ConditionsFromJson(const Reader& rd, const json& j,
                                          const std::string& path) {
  FlowConditions c;
  for (auto [slot, key] :
       {std::pair{&c.mach, "mach"}, std::pair{&c.mach_nominal, "mach_nominal"},
        std::pair{&c.dynamic_pressure_pa, "dynamic_pressure_pa"},
        std::pair{&c.static_pressure_pa, "static_pressure_pa"},
        std::pair{&c.temperature_k, "temperature_k"}, std::pair{&c.density_kg_m3, "density_kg_m3"},
        std::pair{&c.speed_m_s, "speed_m_s"}, std::pair{&c.reynolds, "reynolds"}}) {
    auto v = rd.Number(j, path, key);
    if (!v) return std::unexpected(v.error());
    *slot = *v;
  }
  auto rh = rd.OptionalNumber(j, path, "relative_humidity_pct", 0.0);
  if (!rh) return std::unexpected(rh.error());
  c.relative_humidity_pct = std::isfinite(*rh) ? *rh : 0.0;
  return c;
}

Result<InputScaling> ScalingFromJson(const Reader& rd, const json& j, const std::string& path) {
  auto centre = rd.Numbers(j, path, "input_centre");
  auto half = rd.Numbers(j, path, "input_half_range");
  if (!centre) return std::unexpected(centre.error());
  if (!half) return std::unexpected(half.error());
  if (centre->size() != 2 || half->size() != 2)
    return rd.Fail(path, "input scaling needs 2 values");
  InputScaling s;
  s.centre = {(*centre)[0], (*centre)[1]};
  s.half_range = {(*half)[0], (*half)[1]};
  return s;
}

// Informational CV table (RMSE per candidate order and output); unknown entries are null.
Status CrossValidationFromJson(const Reader& rd, const json& j, const std::string& path,
                               SpeedCalibration& s) {
  auto min_order = rd.Integer(j, path, "min_order");
  auto rmse = rd.Member(j, path, "rmse");
  if (!min_order) return std::unexpected(min_order.error());
  if (!rmse) return std::unexpected(rmse.error());
  s.cv_min_order = *min_order;
  for (int k = 0; k < kSurfaceOutputCount; ++k) {
    const std::string name(OutputName(k));
    auto col = rd.Member(**rmse, path + ".rmse", name.c_str());
    if (!col) return std::unexpected(col.error());
    if (!(*col)->is_array()) return rd.Fail(path + ".rmse." + name, "expected an array");
    if (k == 0) s.cv_rmse.resize(static_cast<Eigen::Index>((*col)->size()), kSurfaceOutputCount);
    if (static_cast<Eigen::Index>((*col)->size()) != s.cv_rmse.rows()) {
      return rd.Fail(path + ".rmse." + name, "length differs from alpha_deg");
    }
    for (std::size_t r = 0; r < (*col)->size(); ++r) {
      const json& v = (**col)[r];
      s.cv_rmse(static_cast<Eigen::Index>(r), k) =
          v.is_number() ? v.get<double>() : std::numeric_limits<double>::infinity();
    }
  }
  return {};
}

Result<SpeedCalibration> SpeedFromJson(const Reader& rd, const json& j, const std::string& path) {
  if (auto known = rd.OnlyKnown(j, path,
                                {"conditions", "method", "max_cone_deg", "n_fit", "surfaces",
                                 "cross_validation", "local", "methods"});
      !known)
    return std::unexpected(known.error());
  SpeedCalibration s;
  auto cond = rd.Member(j, path, "conditions");
  auto method = rd.String(j, path, "method");
  auto cone = rd.Number(j, path, "max_cone_deg");
  auto n_fit = rd.Integer(j, path, "n_fit");
  if (!cond) return std::unexpected(cond.error());
  if (!method) return std::unexpected(method.error());
  if (!cone) return std::unexpected(cone.error());
  if (!n_fit) return std::unexpected(n_fit.error());
  auto c = ConditionsFromJson(rd, **cond, path + ".conditions");
  if (!c) return std::unexpected(c.error());
  s.conditions = *c;
  s.max_cone_deg = *cone;
  s.n_fit = *n_fit;
  if (*method == "mixed") {
    auto methods = rd.Member(j, path, "methods");
    if (!methods) return std::unexpected(methods.error());
    for (int k = 0; k < kSurfaceOutputCount; ++k) {
      auto text = rd.String(**methods, path + ".methods", std::string(OutputName(k)).c_str());
      if (!text) return std::unexpected(text.error());
      auto m = ParseSurfaceMethod(*text);
      if (!m || *m == SurfaceMethod::kAuto) {
        return rd.Fail(path + ".methods." + std::string(OutputName(k)),
                       "expected poly or local, not '" + *text + "'");
      }
      s.methods[k] = *m;
    }
  } else {
    auto m = ParseSurfaceMethod(*method);
    if (!m || *m == SurfaceMethod::kAuto) {
      return rd.Fail(path + ".method", "expected poly, local or mixed, not '" + *method + "'");
    }
    s.SetMethod(*m);
  }
  if (s.UsesPolynomials()) {
    auto surfaces = rd.Member(j, path, "surfaces");
    if (!surfaces) return std::unexpected(surfaces.error());
    for (int k = 0; k < kSurfaceOutputCount; ++k) {
      const std::string name(OutputName(k));
      const std::string sp = path + ".surfaces." + name;
      auto sj = rd.Member(**surfaces, path + ".surfaces", name.c_str());
      if (!sj) return std::unexpected(sj.error());
      if (rd.OptionalString(**sj, "basis") != kBasis) {
        return rd.Fail(sp + ".basis", "unsupported basis (expected " + std::string(kBasis) + ")");
      }
      auto order = rd.Integer(**sj, sp, "order");
      auto coef = rd.Numbers(**sj, sp, "coefficients");
      auto scaling = ScalingFromJson(rd, **sj, sp);
      if (!order) return std::unexpected(order.error());
      if (!coef) return std::unexpected(coef.error());
      if (!scaling) return std::unexpected(scaling.error());
      s.surfaces[k] = PolynomialSurface{*order, *scaling, *coef};
      if (auto ok = s.surfaces[k].Validate(); !ok) return rd.Fail(sp, ok.error().message);
    }
    if (j.contains("cross_validation")) {
      auto cv = CrossValidationFromJson(rd, j["cross_validation"], path + ".cross_validation", s);
      if (!cv) return std::unexpected(cv.error());
    }
    if (!s.UsesLocal()) return s;
  }
  auto local = rd.Member(j, path, "local");
  if (!local) return std::unexpected(local.error());
  const std::string lp = path + ".local";
  auto scaling = ScalingFromJson(rd, **local, lp);
  auto points = rd.Member(**local, lp, "points");
  auto settings = rd.Member(**local, lp, "settings");
  if (!scaling) return std::unexpected(scaling.error());
  if (!points) return std::unexpected(points.error());
  if (!settings) return std::unexpected(settings.error());
  auto x = rd.Numbers(**points, lp + ".points", "cp_yaw");
  auto y = rd.Numbers(**points, lp + ".points", "cp_pitch");
  if (!x) return std::unexpected(x.error());
  if (!y) return std::unexpected(y.error());
  Eigen::MatrixXd values(static_cast<Eigen::Index>(x->size()), kSurfaceOutputCount);
  std::vector<LocalFitSetting> fit_settings;
  std::vector<double> loo;
  for (int k = 0; k < kSurfaceOutputCount; ++k) {
    const std::string name(OutputName(k));
    auto col = rd.Numbers(**points, lp + ".points", name.c_str());
    if (!col) return std::unexpected(col.error());
    if (col->size() != x->size())
      return rd.Fail(lp + ".points." + name, "length differs from cp_yaw");
    for (std::size_t r = 0; r < col->size(); ++r)
      values(static_cast<Eigen::Index>(r), k) = (*col)[r];
    auto sj = rd.Member(**settings, lp + ".settings", name.c_str());
    if (!sj) return std::unexpected(sj.error());
    auto nb = rd.Integer(**sj, lp + ".settings." + name, "neighbours");
    auto deg = rd.Integer(**sj, lp + ".settings." + name, "degree");
    if (!nb) return std::unexpected(nb.error());
    if (!deg) return std::unexpected(deg.error());
    fit_settings.push_back({*nb, *deg});
    if ((*sj)->contains("loo_rmse")) {
      auto r = rd.Number(**sj, lp + ".settings." + name, "loo_rmse");
      if (!r) return std::unexpected(r.error());
      loo.push_back(*r);
    }
  }
  if (!loo.empty() && loo.size() != fit_settings.size()) {
    return rd.Fail(lp + ".settings", "loo_rmse given for some outputs only");
  }
  auto built =
      LocalSurface::FromPoints(*x, *y, std::move(values), *scaling, fit_settings, std::move(loo));
  if (!built) return rd.Fail(lp, built.error().message);
  s.local = std::make_shared<const LocalSurface>(std::move(*built));
  return s;
}

}  // namespace

Result<CalibrationDocument> ParseCalibrationJson(std::string_view bytes, std::string_view source) {
  const Reader rd{std::string(source)};
  auto parsed =
      rd.ParseDocument(bytes, kCalibrationSchema, kCalibrationSchemaVersion, "calibration file");
  if (!parsed) return std::unexpected(parsed.error());
  const json& doc = *parsed;
  // One rule for every probecal document: a member no version defines is an error, not ignored.
  if (auto known =
          rd.OnlyKnown(doc, "",
                       {"schema", "schema_version", "probe", "coefficients", "angle_convention",
                        "min_denominator_fraction", "cone_margin_deg", "speed_variable", "speeds",
                        "validation", "speed_reports", "warnings", "provenance", "uncertainty"});
      !known)
    return std::unexpected(known.error());
  CalibrationDocument d;
  ProbeCalibration& c = d.calibration;
  auto probe = rd.Member(doc, "", "probe");
  if (!probe) return std::unexpected(probe.error());
  auto p = ProbeFromJson(rd, **probe);
  if (!p) return std::unexpected(p.error());
  c.probe = *p;
  auto coef = rd.String(doc, "", "coefficients");
  if (!coef) return std::unexpected(coef.error());
  auto def = ParseCoefficientDefinition(*coef);
  if (!def) return rd.Fail("coefficients", def.error().message);
  c.coefficients = *def;
  auto frac = rd.Number(doc, "", "min_denominator_fraction");
  if (!frac) return std::unexpected(frac.error());
  c.min_denominator_fraction = *frac;
  auto margin = rd.OptionalNumber(doc, "", "cone_margin_deg", 1.0);
  if (!margin) return std::unexpected(margin.error());
  c.cone_margin_deg = *margin;
  auto var = rd.String(doc, "", "speed_variable");
  if (!var) return std::unexpected(var.error());
  auto sv = ParseSpeedVariable(*var);
  if (!sv) return rd.Fail("speed_variable", sv.error().message);
  c.speed_variable = *sv;
  auto speeds = rd.Member(doc, "", "speeds");
  if (!speeds) return std::unexpected(speeds.error());
  if (!(*speeds)->is_array()) return rd.Fail("speeds", "expected an array");
  for (std::size_t k = 0; k < (*speeds)->size(); ++k) {
    auto s = SpeedFromJson(rd, (**speeds)[k], "speeds[" + std::to_string(k) + "]");
    if (!s) return std::unexpected(s.error());
    c.speeds.push_back(std::move(*s));
  }
  if (auto ok = c.Validate(); !ok) return rd.Fail("calibration", ok.error().message);
  if (doc.contains("validation") && doc["validation"].is_object()) {
    auto v = report_json::ValidationFromJson(rd, doc["validation"], "validation");
    if (!v) return std::unexpected(v.error());
    d.validation = *v;
  }
  if (doc.contains("speed_reports") && doc["speed_reports"].is_array()) {
    const json& reports = doc["speed_reports"];
    for (std::size_t k = 0; k < reports.size(); ++k) {
      auto r = report_json::SpeedReportFromJson(rd, reports[k],
                                                "speed_reports[" + std::to_string(k) + "]");
      if (!r) return std::unexpected(r.error());
      d.speed_reports.push_back(std::move(*r));
    }
  }
  if (doc.contains("provenance") && doc["provenance"].is_object()) {
    const json& pj = doc["provenance"];
    d.provenance.software = rd.OptionalString(pj, "software");
    d.provenance.created_utc = rd.OptionalString(pj, "created_utc");
    d.provenance.command = rd.OptionalString(pj, "command");
    if (pj.contains("sources") && pj["sources"].is_array()) {
      for (const json& f : pj["sources"]) {
        SourceFile sf{rd.OptionalString(f, "path"), rd.OptionalString(f, "sha256"), 0};
        if (f.contains("bytes") && f["bytes"].is_number_unsigned())
          sf.bytes = f["bytes"].get<std::uint64_t>();
        d.provenance.sources.push_back(sf);
      }
    }
  }
  if (doc.contains("warnings") && doc["warnings"].is_array()) {
    for (const json& w : doc["warnings"]) {
      if (w.is_string()) d.warnings.push_back(w.get<std::string>());
    }
  }
  if (doc.contains("uncertainty") && doc["uncertainty"].is_object()) {
    const json& uj = doc["uncertainty"];
    UncertaintyMap u;
    auto draws = rd.Integer(uj, "uncertainty", "draws");
    auto sigma = rd.Number(uj, "uncertainty", "transducer_sigma_pa");
    if (!draws) return std::unexpected(draws.error());
    if (!sigma) return std::unexpected(sigma.error());
    u.draws = *draws;
    u.transducer_sigma_pa = *sigma;
    if (uj.contains("seed") && uj["seed"].is_number_unsigned())
      u.seed = uj["seed"].get<std::uint64_t>();
    auto points = rd.Member(uj, "uncertainty", "points");
    if (!points) return std::unexpected(points.error());
    for (std::size_t i = 0; i < (*points)->size(); ++i) {
      const json& row = (**points)[i];
      const std::string path = "uncertainty.points[" + std::to_string(i) + "]";
      if (!row.is_array() || row.size() != 5) return rd.Fail(path, "expected 5 numbers");
      std::array<double, 5> v{};
      for (std::size_t col = 0; col < 5; ++col) {
        if (!row[col].is_number()) return rd.Fail(path, "expected 5 numbers");
        v[col] = row[col].get<double>();
      }
      u.points.push_back({v[0], v[1], v[2], v[3], v[4]});
    }
    auto stat = [&](const char* group, const char* key) -> Result<double> {
      auto g = rd.Member(uj, "uncertainty", group);
      if (!g) return std::unexpected(g.error());
      return rd.Number(**g, std::string("uncertainty.") + group, key);
    };
    double* slots[] = {&u.median_sigma_alpha_deg, &u.median_sigma_beta_deg,
                       &u.median_sigma_speed_rel, &u.max_sigma_alpha_deg,
                       &u.max_sigma_beta_deg,     &u.max_sigma_speed_rel};
    const char* keys[] = {"sigma_alpha_deg", "sigma_beta_deg", "sigma_speed_rel"};
    for (int k = 0; k < 6; ++k) {
      auto v = stat(k < 3 ? "median" : "max", keys[k % 3]);
      if (!v) return std::unexpected(v.error());
      *slots[k] = *v;
    }
    d.uncertainty = std::move(u);
  }
  return d;
}

Result<CalibrationDocument> ReadCalibrationFile(const std::filesystem::path& path) {
  auto bytes = ReadFileBytes(path, kMaxJsonDocumentBytes);
  if (!bytes) return std::unexpected(bytes.error());
  return ParseCalibrationJson(*bytes, path.string());
}

}  // namespace probecal::calibration
