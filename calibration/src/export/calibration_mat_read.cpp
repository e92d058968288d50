// Reading the MATLAB export: every field checked for class and size; errors name the file and
// the MATLAB path of the field (e.g. probecal_calibration.speeds(2).surfaces.beta_deg.order).
#include <cerrno>
#include <cstring>
#include <fstream>
#include <memory>

#include <Eigen/Core>

#include "../calibration_file_format.hpp"
#include "calibration_mat_read.hpp"
#include "export_common.hpp"
#include "mat_support.hpp"
#include "probecal/calibration/calibration_mat.hpp"

namespace probecal::calibration {
namespace {

using mat::Indexed;

// The value-filling part of the reader: one function per struct of the layout.
class DocumentReader {
 public:
  explicit DocumentReader(const mat::Reader& rd) : rd_(rd) {}

  Result<ProbeDescription> Probe(matvar_t* top, const std::string& path) const {
    PROBECAL_EXPORT_GET(pv, rd_.Member(top, path, "probe"));
    const std::string pp = path + ".probe";
    ProbeDescription p;
    PROBECAL_EXPORT_GET(serial, rd_.Text(*pv, pp, "serial"));
    PROBECAL_EXPORT_GET(model, rd_.Text(*pv, pp, "model"));
    PROBECAL_EXPORT_GET(numbering, rd_.Text(*pv, pp, "port_numbering"));
    PROBECAL_EXPORT_GET(notes, rd_.Text(*pv, pp, "notes"));
    PROBECAL_EXPORT_GET(holes, rd_.Integer(*pv, pp, "holes", 1, 64));
    p.serial = *serial;
    p.model = *model;
    p.port_numbering = *numbering;
    p.notes = *notes;
    p.hole_count = static_cast<int>(*holes);
    PROBECAL_EXPORT_GET(ports, rd_.Member(*pv, pp, "ports"));
    for (auto [slot, key] : {std::pair{&p.ports.centre, "centre"},
                             std::pair{&p.ports.right, "right"}, std::pair{&p.ports.left, "left"},
                             std::pair{&p.ports.down, "down"}, std::pair{&p.ports.up, "up"}}) {
      PROBECAL_EXPORT_GET(v, rd_.Integer(*ports, pp + ".ports", key, 1, 64));
      *slot = static_cast<int>(*v);
    }
    PROBECAL_EXPORT_GET(body, rd_.Optional(*ports, pp + ".ports", "body_static"));
    if (*body) {
      PROBECAL_EXPORT_GET(v, rd_.Integer(*ports, pp + ".ports", "body_static", 1, 64));
      p.ports.body_static = static_cast<int>(*v);
    }
    PROBECAL_EXPORT_GET(tip, rd_.Member(*pv, pp, "tip"));
    PROBECAL_EXPORT_GET(shape_text, rd_.Text(*tip, pp + ".tip", "shape"));
    auto shape = ParseTipShape(*shape_text);
    if (!shape) return rd_.Fail(pp + ".tip.shape", shape.error().message);
    p.tip.shape = *shape;
    for (auto [slot, key] : {std::pair{&p.tip.diameter_m, "diameter_m"},
                             std::pair{&p.tip.cone_half_angle_deg, "cone_half_angle_deg"},
                             std::pair{&p.tip.hole_angle_deg, "hole_angle_deg"}}) {
      PROBECAL_EXPORT_GET(v, rd_.Optional(*tip, pp + ".tip", key));
      *slot = *v;
    }
    return p;
  }

  Result<InputScaling> Scaling(matvar_t* s, const std::string& path) const {
    PROBECAL_EXPORT_GET(c, rd_.Doubles(s, path, "input_centre", 1, 2));
    PROBECAL_EXPORT_GET(h, rd_.Doubles(s, path, "input_half_range", 1, 2));
    InputScaling sc;
    sc.centre = {c->values[0], c->values[1]};
    sc.half_range = {h->values[0], h->values[1]};
    return sc;
  }

  Result<PolynomialSurface> Surface(matvar_t* s, const std::string& path) const {
    PROBECAL_EXPORT_GET(basis, rd_.Text(s, path, "basis"));
    if (*basis != file_format::kBasis) {
      return rd_.Fail(path + ".basis",
                      "unsupported basis (expected " + std::string(file_format::kBasis) + ")");
    }
    PROBECAL_EXPORT_GET(order, rd_.Integer(s, path, "order", 0, kMaxSurfaceOrder));
    const int n = TermCount(static_cast<int>(*order));
    PROBECAL_EXPORT_GET(exponents, rd_.Doubles(s, path, "exponents", n, 2));
    PROBECAL_EXPORT_GET(coefs, rd_.Doubles(s, path, "coefficients", n, 1));
    PROBECAL_EXPORT_GET(scaling, Scaling(s, path));
    const auto terms = export_format::TermExponents(static_cast<int>(*order));
    for (std::size_t t = 0; t < terms.size(); ++t) {
      if ((*exponents)(t, 0) != terms[t].first || (*exponents)(t, 1) != terms[t].second) {
        return rd_.Fail(path + ".exponents",
                        "row " + std::to_string(t + 1) + " is not the documented term order");
      }
    }
    PolynomialSurface p{static_cast<int>(*order), *scaling, std::move(coefs->values)};
    if (auto ok = p.Validate(); !ok) return rd_.Fail(path, ok.error().message);
    return p;
  }

  Result<std::shared_ptr<const LocalSurface>> Local(matvar_t* l, const std::string& path) const {
    PROBECAL_EXPORT_GET(scaling, Scaling(l, path));
    PROBECAL_EXPORT_GET(nb, rd_.Doubles(l, path, "neighbours", 1, kSurfaceOutputCount));
    PROBECAL_EXPORT_GET(deg, rd_.Doubles(l, path, "degree", 1, kSurfaceOutputCount));
    PROBECAL_EXPORT_GET(loo, rd_.Doubles(l, path, "loo_rmse", -1, -1));
    PROBECAL_EXPORT_GET(x, rd_.Doubles(l, path, "cp_yaw", -1, 1));
    PROBECAL_EXPORT_GET(y, rd_.Doubles(l, path, "cp_pitch", static_cast<long>(x->rows), 1));
    PROBECAL_EXPORT_GET(
        v, rd_.Doubles(l, path, "values", static_cast<long>(x->rows), kSurfaceOutputCount));
    if (!loo->values.empty() && (loo->rows != 1 || loo->cols != kSurfaceOutputCount)) {
      return rd_.Fail(path + ".loo_rmse", "expected [] or 1x4");
    }
    std::vector<LocalFitSetting> settings;
    for (int k = 0; k < kSurfaceOutputCount; ++k) {
      settings.push_back({static_cast<int>(nb->values[k]), static_cast<int>(deg->values[k])});
      if (settings.back().neighbours != nb->values[k] || settings.back().degree != deg->values[k]) {
        return rd_.Fail(path, "neighbours and degree must be integers");
      }
    }
    Eigen::MatrixXd values = Eigen::Map<const Eigen::MatrixXd>(
        v->values.data(), static_cast<Eigen::Index>(v->rows), static_cast<Eigen::Index>(v->cols));
    auto built =
        LocalSurface::FromPoints(std::move(x->values), std::move(y->values), std::move(values),
                                 *scaling, std::move(settings), std::move(loo->values));
    if (!built) return rd_.Fail(path, built.error().message);
    return std::make_shared<const LocalSurface>(std::move(*built));
  }

  Result<SpeedCalibration> Speed(matvar_t* speeds, const std::string& list, std::size_t k) const {
    const std::string path = Indexed(list, k);
    SpeedCalibration s;
    PROBECAL_EXPORT_GET(cond, rd_.Member(speeds, list, "conditions", k));
    FlowConditions& f = s.conditions;
    for (auto [slot, key] :
         {std::pair{&f.mach, "mach"}, std::pair{&f.mach_nominal, "mach_nominal"},
          std::pair{&f.dynamic_pressure_pa, "dynamic_pressure_pa"},
          std::pair{&f.static_pressure_pa, "static_pressure_pa"},
          std::pair{&f.temperature_k, "temperature_k"},
          std::pair{&f.relative_humidity_pct, "relative_humidity_pct"},
          std::pair{&f.density_kg_m3, "density_kg_m3"}, std::pair{&f.speed_m_s, "speed_m_s"},
          std::pair{&f.reynolds, "reynolds"}}) {
      PROBECAL_EXPORT_GET(v, rd_.Number(*cond, path + ".conditions", key));
      *slot = *v;
    }
    PROBECAL_EXPORT_GET(method_text, rd_.Text(speeds, list, "method", k));
    auto methods = ParseMethods(*method_text);
    if (!methods) return rd_.Fail(path + ".method", methods.error().message);
    s.methods = *methods;
    PROBECAL_EXPORT_GET(cone, rd_.Number(speeds, list, "max_cone_deg", k));
    PROBECAL_EXPORT_GET(n_fit, rd_.Integer(speeds, list, "n_fit", 0, 1'000'000'000, k));
    PROBECAL_EXPORT_GET(min_order, rd_.Integer(speeds, list, "cv_min_order", 0, 64, k));
    PROBECAL_EXPORT_GET(cv, rd_.Doubles(speeds, list, "cv_rmse", -1, -1, k));
    s.max_cone_deg = *cone;
    s.n_fit = static_cast<int>(*n_fit);
    s.cv_min_order = static_cast<int>(*min_order);
    if (!cv->values.empty() && cv->cols != kSurfaceOutputCount) {
      return rd_.Fail(path + ".cv_rmse", "expected one column per output");
    }
    s.cv_rmse =
        Eigen::Map<const Eigen::MatrixXd>(cv->values.data(), static_cast<Eigen::Index>(cv->rows),
                                          static_cast<Eigen::Index>(cv->cols));
    if (s.UsesPolynomials()) {
      PROBECAL_EXPORT_GET(surfaces, rd_.Member(speeds, list, "surfaces", k));
      for (int j = 0; j < kSurfaceOutputCount; ++j) {
        const std::string name(OutputName(j));
        PROBECAL_EXPORT_GET(sv, rd_.Member(*surfaces, path + ".surfaces", name.c_str()));
        PROBECAL_EXPORT_GET(p, Surface(*sv, path + ".surfaces." + name));
        s.surfaces[j] = std::move(*p);
      }
    }
    if (s.UsesLocal()) {
      PROBECAL_EXPORT_GET(lv, rd_.Member(speeds, list, "local", k));
      PROBECAL_EXPORT_GET(local, Local(*lv, path + ".local"));
      s.local = std::move(*local);
    }
    return s;
  }

 private:
  const mat::Reader& rd_;
};

}  // namespace

Result<CalibrationDocument> ReadCalibrationMat(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return std::unexpected(Error{ErrorCode::kIo, "is a directory, not a file", file, 0, -1});
  }
  if (std::ifstream probe(path, std::ios::binary); !probe) {
    return std::unexpected(
        Error{ErrorCode::kIo, std::string("cannot open: ") + std::strerror(errno), file, 0, -1});
  }
  mat::File mat(Mat_Open(file.c_str(), MAT_ACC_RDONLY));
  if (!mat) {
    return std::unexpected(
        Error{ErrorCode::kParse, "not a MAT file (matio cannot open it)", file, 0, -1});
  }
  const std::string top_name(kMatVariable);
  mat::Var top(Mat_VarRead(mat.get(), top_name.c_str()));
  if (!top) {
    return std::unexpected(
        Error{ErrorCode::kParse, "has no readable variable '" + top_name + "'", file, 0, -1});
  }
  const mat::Reader rd(file);
  const std::string& tp = top_name;
  PROBECAL_EXPORT_GET(schema, rd.Text(top.get(), tp, "schema"));
  if (*schema != kMatSchema) {
    return rd.Fail(tp + ".schema",
                   "is '" + *schema + "', expected '" + std::string(kMatSchema) + "'");
  }
  PROBECAL_EXPORT_GET(version, rd.Integer(top.get(), tp, "schema_version", 0, 1'000'000));
  if (*version != kMatSchemaVersion) {
    return rd.Fail(tp + ".schema_version", "version " + std::to_string(*version) +
                                               " is not supported (this build reads version " +
                                               std::to_string(kMatSchemaVersion) + ")");
  }
  const DocumentReader reader(rd);
  CalibrationDocument d;
  ProbeCalibration& c = d.calibration;
  PROBECAL_EXPORT_GET(probe, reader.Probe(top.get(), tp));
  c.probe = std::move(*probe);
  PROBECAL_EXPORT_GET(def_text, rd.Text(top.get(), tp, "coefficients"));
  auto def = ParseCoefficientDefinition(*def_text);
  if (!def) return rd.Fail(tp + ".coefficients", def.error().message);
  c.coefficients = *def;
  PROBECAL_EXPORT_GET(frac, rd.Number(top.get(), tp, "min_denominator_fraction"));
  PROBECAL_EXPORT_GET(margin, rd.Number(top.get(), tp, "cone_margin_deg"));
  c.min_denominator_fraction = *frac;
  c.cone_margin_deg = *margin;
  PROBECAL_EXPORT_GET(var_text, rd.Text(top.get(), tp, "speed_variable"));
  auto var = ParseSpeedVariable(*var_text);
  if (!var) return rd.Fail(tp + ".speed_variable", var.error().message);
  c.speed_variable = *var;
  PROBECAL_EXPORT_GET(speeds, rd.Member(top.get(), tp, "speeds"));
  PROBECAL_EXPORT_GET(n_speeds, rd.StructCount(*speeds, tp + ".speeds"));
  for (std::size_t k = 0; k < *n_speeds; ++k) {
    PROBECAL_EXPORT_GET(s, reader.Speed(*speeds, tp + ".speeds", k));
    c.speeds.push_back(std::move(*s));
  }
  if (auto ok = c.Validate(); !ok) return rd.Fail(tp, ok.error().message);
  PROBECAL_EXPORT_TRY(mat_read::ReadReports(rd, top.get(), tp, d));
  return d;
}

}  // namespace probecal::calibration
