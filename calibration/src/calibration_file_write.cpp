// Writing the calibration file and the fit summary (format in docs/calibration-file.md).
#include "probecal/calibration/calibration_file.hpp"

#include "calibration_file_format.hpp"
#include "probecal/core/json_reader.hpp"
#include "report_json.hpp"

namespace probecal::calibration {
namespace {

using file_format::kAngleConvention;
using file_format::kBasis;
using json_support::Num;
using nlohmann::json;

json OptionalToJson(const std::optional<double>& v) { return v ? Num(*v) : json(nullptr); }

json ProbeToJson(const ProbeDescription& p) {
  json ports = {{"centre", p.ports.centre},
                {"right", p.ports.right},
                {"left", p.ports.left},
                {"down", p.ports.down},
                {"up", p.ports.up}};
  ports["body_static"] = p.ports.body_static ? json(*p.ports.body_static) : json(nullptr);
  return json{{"serial", p.serial},
              {"model", p.model},
              {"holes", p.hole_count},
              {"port_numbering", p.port_numbering},
              {"ports", ports},
              {"tip",
               {{"shape", std::string(ToString(p.tip.shape))},
                {"diameter_m", OptionalToJson(p.tip.diameter_m)},
                {"cone_half_angle_deg", OptionalToJson(p.tip.cone_half_angle_deg)},
                {"hole_angle_deg", OptionalToJson(p.tip.hole_angle_deg)}}},
              {"notes", p.notes}};
}

json ConditionsToJson(const FlowConditions& c) {
  return json{{"mach", Num(c.mach)},
              {"mach_nominal", Num(c.mach_nominal)},
              {"dynamic_pressure_pa", Num(c.dynamic_pressure_pa)},
              {"static_pressure_pa", Num(c.static_pressure_pa)},
              {"temperature_k", Num(c.temperature_k)},
              {"relative_humidity_pct", Num(c.relative_humidity_pct)},
              {"density_kg_m3", Num(c.density_kg_m3)},
              {"speed_m_s", Num(c.speed_m_s)},
              {"reynolds", Num(c.reynolds)}};
}

json SpeedToJson(const SpeedCalibration& s) {
  json j = {{"conditions", ConditionsToJson(s.conditions)},
            {"method", std::string(s.MethodLabel())},
            {"max_cone_deg", s.max_cone_deg},
            {"n_fit", s.n_fit}};
  if (s.UsesPolynomials() && s.UsesLocal()) {
    json methods = json::object();
    for (int k = 0; k < kSurfaceOutputCount; ++k) {
      methods[std::string(OutputName(k))] = std::string(ToString(s.methods[k]));
    }
    j["methods"] = methods;
  }
  if (s.UsesPolynomials()) {
    json surfaces = json::object();
    for (int k = 0; k < kSurfaceOutputCount; ++k) {
      const PolynomialSurface& p = s.surfaces[k];
      surfaces[std::string(OutputName(k))] = {
          {"basis", kBasis},
          {"order", p.order},
          {"input_centre", {p.scaling.centre[0], p.scaling.centre[1]}},
          {"input_half_range", {p.scaling.half_range[0], p.scaling.half_range[1]}},
          {"coefficients", p.coefficients}};
    }
    j["surfaces"] = surfaces;
    if (s.cv_rmse.size() > 0) {
      json rmse = json::object();
      for (int k = 0; k < kSurfaceOutputCount && k < s.cv_rmse.cols(); ++k) {
        json col = json::array();
        for (Eigen::Index r = 0; r < s.cv_rmse.rows(); ++r) col.push_back(Num(s.cv_rmse(r, k)));
        rmse[std::string(OutputName(k))] = col;
      }
      j["cross_validation"] = {{"min_order", s.cv_min_order}, {"rmse", rmse}};
    }
  }
  if (s.UsesLocal()) {
    const LocalSurface& l = *s.local;
    json points = {{"cp_yaw", l.x()}, {"cp_pitch", l.y()}};
    json settings = json::object();
    for (int k = 0; k < kSurfaceOutputCount; ++k) {
      std::vector<double> col(l.values().rows());
      for (Eigen::Index r = 0; r < l.values().rows(); ++r) col[r] = l.values()(r, k);
      points[std::string(OutputName(k))] = col;
      settings[std::string(OutputName(k))] = {{"neighbours", l.settings()[k].neighbours},
                                              {"degree", l.settings()[k].degree}};
      if (!l.loo_rmse().empty()) {
        settings[std::string(OutputName(k))]["loo_rmse"] = Num(l.loo_rmse()[k]);
      }
    }
    j["local"] = {{"input_centre", {l.scaling().centre[0], l.scaling().centre[1]}},
                  {"input_half_range", {l.scaling().half_range[0], l.scaling().half_range[1]}},
                  {"settings", settings},
                  {"points", points}};
  }
  return j;
}

}  // namespace

CalibrationDocument MakeDocument(const FitResult& fit, Provenance provenance) {
  CalibrationDocument d;
  d.calibration = fit.calibration;
  d.validation = fit.validation;
  d.speed_reports = fit.speeds;
  d.warnings = fit.warnings;
  d.provenance = std::move(provenance);
  return d;
}

namespace {

json UncertaintyToJson(const UncertaintyMap& u) {
  json points = json::array();
  for (const auto& p : u.points) {
    points.push_back(
        {p.alpha_deg, p.beta_deg, p.sigma_alpha_deg, p.sigma_beta_deg, p.sigma_speed_rel});
  }
  return {{"method", "monte-carlo"},
          {"draws", u.draws},
          {"seed", u.seed},
          {"transducer_sigma_pa", u.transducer_sigma_pa},
          {"columns",
           {"alpha_deg", "beta_deg", "sigma_alpha_deg", "sigma_beta_deg", "sigma_speed_rel"}},
          {"points", points},
          {"median",
           {{"sigma_alpha_deg", u.median_sigma_alpha_deg},
            {"sigma_beta_deg", u.median_sigma_beta_deg},
            {"sigma_speed_rel", u.median_sigma_speed_rel}}},
          {"max",
           {{"sigma_alpha_deg", u.max_sigma_alpha_deg},
            {"sigma_beta_deg", u.max_sigma_beta_deg},
            {"sigma_speed_rel", u.max_sigma_speed_rel}}}};
}

}  // namespace

std::string WriteCalibrationJson(const CalibrationDocument& d) {
  const ProbeCalibration& c = d.calibration;
  json speeds = json::array();
  for (const auto& s : c.speeds) speeds.push_back(SpeedToJson(s));
  json sources = json::array();
  for (const auto& f : d.provenance.sources) {
    sources.push_back({{"path", f.path}, {"sha256", f.sha256}, {"bytes", f.bytes}});
  }
  json reports = json::array();
  for (const auto& r : d.speed_reports) reports.push_back(report_json::SpeedReportToJson(r));
  json doc = {
      {"schema", kCalibrationSchema},
      {"schema_version", kCalibrationSchemaVersion},
      {"probe", ProbeToJson(c.probe)},
      {"coefficients", std::string(ToString(c.coefficients))},
      {"angle_convention", kAngleConvention},
      {"min_denominator_fraction", c.min_denominator_fraction},
      {"cone_margin_deg", c.cone_margin_deg},
      {"speed_variable", std::string(ToString(c.speed_variable))},
      {"speeds", speeds},
      {"validation", d.validation ? report_json::ValidationToJson(*d.validation) : json(nullptr)},
      {"speed_reports", reports},
      {"warnings", d.warnings},
      {"provenance",
       {{"software", d.provenance.software},
        {"created_utc", d.provenance.created_utc},
        {"command", d.provenance.command},
        {"sources", sources}}}};
  if (d.uncertainty) doc["uncertainty"] = UncertaintyToJson(*d.uncertainty);
  return doc.dump(1) + "\n";
}

std::string FitSummaryJson(const FitResult& fit, std::string_view calibration_path,
                           std::string_view probe_name) {
  std::array<int, kSurfaceOutputCount> top{};
  for (const auto& s : fit.calibration.speeds) {
    const auto o = s.Orders();
    for (int k = 0; k < kSurfaceOutputCount; ++k) top[k] = std::max(top[k], o[k]);
  }
  json speeds = json::array();
  for (const auto& r : fit.speeds) speeds.push_back(report_json::SpeedReportToJson(r));
  const std::string& serial = fit.calibration.probe.serial;
  json j = {{"probe", probe_name.empty() ? serial : std::string(probe_name)},
            {"serial", serial},
            {"method", std::string(fit.calibration.speeds.front().MethodLabel())},
            {"coefficients", std::string(ToString(fit.calibration.coefficients))},
            {"n_fit", fit.n_fit},
            {"n_validation", fit.n_validation},
            {"orders", report_json::OrdersToJson(top)},
            {"validation", report_json::ValidationToJson(fit.validation)},
            {"speeds", speeds},
            {"gate", {{"passed", fit.gate.passed}, {"failures", fit.gate.failures}}},
            {"warnings", fit.warnings},
            {"calibration_file",
             calibration_path.empty() ? json(nullptr) : json(std::string(calibration_path))}};
  return j.dump(2) + "\n";
}

}  // namespace probecal::calibration
