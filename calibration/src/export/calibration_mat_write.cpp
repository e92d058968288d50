// Writing the MATLAB export: the document as one struct tree (fields in docs/export-formats.md),
// saved by matio into a temporary file beside the target, flushed, then renamed over it.
#include <cerrno>
#include <cstdio>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "../calibration_file_format.hpp"
#include "calibration_mat_layout.hpp"
#include "export_common.hpp"
#include "mat_support.hpp"
#include "probecal/calibration/calibration_mat.hpp"
#include "probecal/core/file_io.hpp"
#include "probecal/core/temporary_files.hpp"

namespace probecal::calibration {
namespace {

using mat::Builder;
using mat::Var;
namespace L = mat_layout;

double D(std::size_t v) { return static_cast<double>(v); }

Var ProbeVar(Builder& b, const ProbeDescription& p) {
  const PortMap& m = p.ports;
  Var ports = b.Struct({{"centre", b.Number(m.centre)},
                        {"right", b.Number(m.right)},
                        {"left", b.Number(m.left)},
                        {"down", b.Number(m.down)},
                        {"up", b.Number(m.up)},
                        {"body_static", m.body_static ? b.Number(*m.body_static) : b.Empty()}});
  Var tip = b.Struct({{"shape", b.Text(ToString(p.tip.shape), "probe.tip.shape")},
                      {"diameter_m", b.Optional(p.tip.diameter_m)},
                      {"cone_half_angle_deg", b.Optional(p.tip.cone_half_angle_deg)},
                      {"hole_angle_deg", b.Optional(p.tip.hole_angle_deg)}});
  return b.Struct({{"serial", b.Text(p.serial, "probe.serial")},
                   {"model", b.Text(p.model, "probe.model")},
                   {"holes", b.Number(p.hole_count)},
                   {"port_numbering", b.Text(p.port_numbering, "probe.port_numbering")},
                   {"ports", std::move(ports)},
                   {"tip", std::move(tip)},
                   {"notes", b.Text(p.notes, "probe.notes")}});
}

Var ConditionsVar(Builder& b, const FlowConditions& c) {
  return b.Struct({{"mach", b.Number(c.mach)},
                   {"mach_nominal", b.Number(c.mach_nominal)},
                   {"dynamic_pressure_pa", b.Number(c.dynamic_pressure_pa)},
                   {"static_pressure_pa", b.Number(c.static_pressure_pa)},
                   {"temperature_k", b.Number(c.temperature_k)},
                   {"relative_humidity_pct", b.Number(c.relative_humidity_pct)},
                   {"density_kg_m3", b.Number(c.density_kg_m3)},
                   {"speed_m_s", b.Number(c.speed_m_s)},
                   {"reynolds", b.Number(c.reynolds)}});
}

Var SurfaceVar(Builder& b, const PolynomialSurface& p) {
  const auto terms = export_format::TermExponents(p.order);
  std::vector<double> exponents(2 * terms.size());  // T x 2, column-major: i then j
  for (std::size_t t = 0; t < terms.size(); ++t) {
    exponents[t] = terms[t].first;
    exponents[terms.size() + t] = terms[t].second;
  }
  return b.Struct({{"basis", b.Text(file_format::kBasis, "basis")},
                   {"order", b.Number(p.order)},
                   {"input_centre", b.Row(p.scaling.centre)},
                   {"input_half_range", b.Row(p.scaling.half_range)},
                   {"exponents", b.Matrix(exponents.data(), terms.size(), 2)},
                   {"coefficients", b.Column(p.coefficients)}});
}

Var LocalVar(Builder& b, const LocalSurface& l) {
  std::vector<double> neighbours, degree;
  for (const auto& s : l.settings()) {
    neighbours.push_back(s.neighbours);
    degree.push_back(s.degree);
  }
  const Eigen::MatrixXd& v = l.values();  // Eigen is column-major, as MATLAB
  return b.Struct({{"input_centre", b.Row(l.scaling().centre)},
                   {"input_half_range", b.Row(l.scaling().half_range)},
                   {"neighbours", b.Row(neighbours)},
                   {"degree", b.Row(degree)},
                   {"loo_rmse", l.loo_rmse().empty() ? b.Empty() : b.Row(l.loo_rmse())},
                   {"cp_yaw", b.Column(l.x())},
                   {"cp_pitch", b.Column(l.y())},
                   {"values", b.Matrix(v.data(), static_cast<std::size_t>(v.rows()),
                                       static_cast<std::size_t>(v.cols()))}});
}

Var SpeedVar(Builder& b, const SpeedCalibration& s) {
  const bool poly = s.UsesPolynomials();
  Var surfaces = b.Empty();
  if (poly) {
    std::vector<mat::Field> fields;
    for (int k = 0; k < kSurfaceOutputCount; ++k) {
      fields.emplace_back(OutputName(k).data(), SurfaceVar(b, s.surfaces[k]));
    }
    surfaces = b.Struct(fields);
  }
  const Eigen::MatrixXd& cv = s.cv_rmse;
  return b.Struct({{"conditions", ConditionsVar(b, s.conditions)},
                   {"method", b.Text(MethodsToText(s.methods), "method")},
                   {"max_cone_deg", b.Number(s.max_cone_deg)},
                   {"n_fit", b.Number(s.n_fit)},
                   {"surfaces", std::move(surfaces)},
                   {"cv_min_order", b.Number(s.cv_min_order)},
                   {"cv_rmse", b.Matrix(cv.data(), static_cast<std::size_t>(cv.rows()),
                                        static_cast<std::size_t>(cv.cols()))},
                   {"local", s.UsesLocal() && s.local ? LocalVar(b, *s.local) : b.Empty()}});
}

Var StatsVar(Builder& b, const ErrorStats& s) {
  return b.Struct({{"n", b.Number(D(s.n))},
                   {"invalid", b.Number(D(s.invalid))},
                   {"rmse", b.Number(s.rmse)},
                   {"max", b.Number(s.max_abs)},
                   {"p95", b.Number(s.p95_abs)},
                   {"bias", b.Number(s.bias)}});
}

Var ValidationVar(Builder& b, const ValidationReport& r) {
  std::vector<Var> bins;
  for (const auto& bin : r.bins) {
    const double a[2] = {bin.alpha_lo_deg, bin.alpha_hi_deg};
    const double be[2] = {bin.beta_lo_deg, bin.beta_hi_deg};
    bins.push_back(b.Struct({{"alpha_deg_range", b.Row(a)},
                             {"beta_deg_range", b.Row(be)},
                             {"alpha_deg", StatsVar(b, bin.alpha_deg)},
                             {"beta_deg", StatsVar(b, bin.beta_deg)},
                             {"q_rel", StatsVar(b, bin.q_rel)}}));
  }
  return b.Struct({{"n_points", b.Number(D(r.n_points))},
                   {"bin_width_deg", b.Number(r.bin_width_deg)},
                   {"alpha_deg", StatsVar(b, r.alpha_deg)},
                   {"beta_deg", StatsVar(b, r.beta_deg)},
                   {"q_rel", StatsVar(b, r.q_rel)},
                   {"bins", b.StructArray(L::kBinFields, std::move(bins))}});
}

Var FlaggedVar(Builder& b, const std::vector<FlaggedPoint>& points) {
  std::vector<Var> items;
  for (const FlaggedPoint& p : points) {
    items.push_back(b.Struct({{"line", b.Number(static_cast<double>(p.line))},
                              {"alpha_deg", b.Number(p.alpha_deg)},
                              {"beta_deg", b.Number(p.beta_deg)},
                              {"quantity", b.Text(p.quantity, "flagged point quantity")},
                              {"residual", b.Number(p.residual)},
                              {"robust_sigma", b.Number(p.score)},
                              {"reason", b.Text(p.reason, "flagged point reason")}}));
  }
  return b.StructArray(L::kFlaggedFields, std::move(items));
}

Var ReportsVar(Builder& b, const std::vector<SpeedFitReport>& reports) {
  std::vector<Var> items;
  for (const auto& r : reports) {
    const double orders[4] = {static_cast<double>(r.orders[0]), static_cast<double>(r.orders[1]),
                              static_cast<double>(r.orders[2]), static_cast<double>(r.orders[3])};
    items.push_back(
        b.Struct({{"source", b.Text(r.source, "speed_reports.source")},
                  {"mach_nominal", b.Number(r.mach_nominal)},
                  {"orders", b.Row(orders)},
                  {"n_fit", b.Number(D(r.n_fit))},
                  {"n_validation", b.Number(D(r.n_validation))},
                  {"low_denominator_fit_points", b.Number(D(r.low_denominator_fit_points))},
                  {"validation", ValidationVar(b, r.validation)},
                  {"methods", b.Text(MethodsToText(r.methods), "speed_reports.methods")},
                  {"loo_rmse_poly", b.Row(r.loo_rmse_poly)},
                  {"loo_rmse_local", b.Row(r.loo_rmse_local)},
                  {"flagged_fit_points", FlaggedVar(b, r.flagged_fit)},
                  {"flagged_validation_points", FlaggedVar(b, r.flagged_validation)},
                  {"validation_without_flagged", ValidationVar(b, r.validation_without_flagged)}}));
  }
  return b.StructArray(L::kReportFields, std::move(items));
}

Var ProvenanceVar(Builder& b, const Provenance& p) {
  std::vector<Var> sources;
  for (const auto& f : p.sources) {
    sources.push_back(b.Struct({{"path", b.Text(f.path, "provenance.sources.path")},
                                {"sha256", b.Text(f.sha256, "provenance.sources.sha256")},
                                {"bytes", b.Number(static_cast<double>(f.bytes))}}));
  }
  return b.Struct({{"software", b.Text(p.software, "provenance.software")},
                   {"created_utc", b.Text(p.created_utc, "provenance.created_utc")},
                   {"command", b.Text(p.command, "provenance.command")},
                   {"sources", b.StructArray(L::kSourceFields, std::move(sources))}});
}

// The Monte Carlo uncertainty map: points is N x 5 (alpha, beta, sigma alpha, sigma beta in deg,
// sigma |U| relative), median and max are 1 x 3 of the three sigmas.
Var UncertaintyVar(Builder& b, const UncertaintyMap& u) {
  std::vector<double> points(u.points.size() * 5);
  const std::size_t n = u.points.size();
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = u.points[i];
    const double row[5] = {p.alpha_deg, p.beta_deg, p.sigma_alpha_deg, p.sigma_beta_deg,
                           p.sigma_speed_rel};
    for (std::size_t c = 0; c < 5; ++c) points[i + c * n] = row[c];
  }
  const std::vector<double> median = {u.median_sigma_alpha_deg, u.median_sigma_beta_deg,
                                      u.median_sigma_speed_rel};
  const std::vector<double> max = {u.max_sigma_alpha_deg, u.max_sigma_beta_deg,
                                   u.max_sigma_speed_rel};
  return b.Struct({{"method", b.Text("monte-carlo", "uncertainty.method")},
                   {"draws", b.Number(u.draws)},
                   {"seed", b.Number(static_cast<double>(u.seed))},
                   {"transducer_sigma_pa", b.Number(u.transducer_sigma_pa)},
                   {"points", b.Matrix(points.data(), n, 5)},
                   {"median", b.Row(median)},
                   {"max", b.Row(max)}});
}

Var DocumentVar(Builder& b, const CalibrationDocument& d) {
  const ProbeCalibration& c = d.calibration;
  std::vector<Var> outputs, speeds, warnings;
  std::vector<double> speed_values;
  for (int k = 0; k < kSurfaceOutputCount; ++k) outputs.push_back(b.Text(OutputName(k), "output"));
  for (const auto& s : c.speeds) {
    speeds.push_back(SpeedVar(b, s));
    speed_values.push_back(c.SpeedValue(s.conditions));
  }
  for (const auto& w : d.warnings) warnings.push_back(b.Text(w, "warnings"));
  return b.Struct({{"schema", b.Text(kMatSchema, "schema")},
                   {"schema_version", b.Number(kMatSchemaVersion)},
                   {"outputs", b.Cell(std::move(outputs))},
                   {"probe", ProbeVar(b, c.probe)},
                   {"coefficients", b.Text(ToString(c.coefficients), "coefficients")},
                   {"angle_convention", b.Text(file_format::kAngleConvention, "angle_convention")},
                   {"min_denominator_fraction", b.Number(c.min_denominator_fraction)},
                   {"cone_margin_deg", b.Number(c.cone_margin_deg)},
                   {"speed_variable", b.Text(ToString(c.speed_variable), "speed_variable")},
                   {"speed_values", b.Row(speed_values)},
                   {"speeds", b.StructArray(L::kSpeedFields, std::move(speeds))},
                   {"validation", d.validation ? ValidationVar(b, *d.validation) : b.Empty()},
                   {"speed_reports", ReportsVar(b, d.speed_reports)},
                   {"warnings", b.Cell(std::move(warnings))},
                   {"provenance", ProvenanceVar(b, d.provenance)},
                   {"uncertainty", d.uncertainty ? UncertaintyVar(b, *d.uncertainty) : b.Empty()}},
                  kMatVariable.data());
}

std::unexpected<Error> IoError(const std::filesystem::path& path, const std::string& what) {
  return std::unexpected(Error{ErrorCode::kIo, what, path.string(), 0, -1});
}

// matio writes `var` to `tmp`.
Status SaveTemporary(matvar_t* var, const std::string& tmp, const std::filesystem::path& path) {
  constexpr const char* kHeader =
      "MATLAB 5.0 MAT-file, written by probecal (probecal.calibration.mat 1)";
  mat::File file(Mat_CreateVer(tmp.c_str(), kHeader, MAT_FT_MAT5));
  if (!file) return IoError(path, "matio cannot create the file");
  if (Mat_VarWrite(file.get(), var, MAT_COMPRESSION_ZLIB) != 0) {
    return IoError(path, "matio failed to write the calibration");
  }
  if (Mat_Close(file.release()) != 0) return IoError(path, "matio failed to close the file");
  return {};
}

}  // namespace

Status WriteCalibrationMat(const CalibrationDocument& document, const std::filesystem::path& path) {
  if (auto ok = document.calibration.Validate(); !ok) {
    return std::unexpected(ok.error().At(path.string()));
  }
  Builder b;
  Var top = DocumentVar(b, document);
  if (auto ok = b.status(); !ok) return std::unexpected(ok.error().At(path.string()));
  // Beside the file the path names (through a link), never over a device or FIFO; a signal
  // during the write removes the temporary.
  auto target = ResolveOutputTarget(path);
  if (!target) return std::unexpected(target.error());
  TemporaryPath tmp;
  auto tmp_path = tmp.Create(*target);
  if (!tmp_path) return std::unexpected(tmp_path.error().At(path.string()));
  if (auto ok = SaveTemporary(top.get(), tmp_path->string(), path); !ok) return ok;
  if (auto ok = tmp.Commit(); !ok) return std::unexpected(ok.error().At(path.string()));
  return {};
}

}  // namespace probecal::calibration
