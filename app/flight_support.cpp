// The calibration a flight configuration names (flight_support.hpp).
#include "flight_support.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "cli_support.hpp"
#include "probecal/core/file_io.hpp"
#include "probecal/core/output/wind_csv.hpp"
#include "probecal/core/output/wind_netcdf.hpp"

#include "store_support.hpp"

namespace probecal::app {

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json ClockOffsetsJson(const flight::AlignedFlight& a) {
  nlohmann::json out = nlohmann::json::array();
  for (const flight::ClockOffset& c : a.offsets) {
    nlohmann::json o = {{"stream", c.stream},
                        {"method", c.method},
                        {"signals", c.signals},
                        {"offset_s", Num(c.offset_s)},
                        {"offset_uncertainty_s", Num(c.uncertainty_s)},
                        {"drift_ppm", Num(c.drift_ppm)},
                        {"drift_uncertainty_ppm", Num(c.drift_uncertainty_ppm)},
                        {"centre_s", Num(c.centre_s)},
                        {"lag_s", Num(c.lag_s)},
                        {"peak_correlation", Num(c.peak_correlation)},
                        {"second_peak_correlation", Num(c.second_peak_correlation)},
                        {"second_peak_lag_s", Num(c.second_peak_lag_s)}};
    nlohmann::json estimates = nlohmann::json::array();
    for (const flight::OffsetEstimate& e : c.estimates) {
      estimates.push_back({{"source", e.source},
                           {"offset_s", Num(e.offset_s)},
                           {"uncertainty_s", Num(e.uncertainty_s)},
                           {"drift_ppm", Num(e.drift_ppm)},
                           {"drift_uncertainty_ppm", Num(e.drift_uncertainty_ppm)},
                           {"used", e.used}});
    }
    o["estimates"] = estimates;
    if (std::isfinite(c.reference_time_constant_s)) {
      o["reference"] = {
          {"time_constant_s", Num(c.reference_time_constant_s)},
          {"time_constant_uncertainty_s", Num(c.reference_time_constant_uncertainty_s)},
          {"average_s", Num(c.reference_average_s)}};
    }
    out.push_back(o);
  }
  return out;
}

Result<ResolvedCalibration> ResolveCalibration(const flight::FlightConfig& config,
                                               const QCommandLineParser& parser) {
  const QString db = parser.value(QStringLiteral("db"));
  return calibration::ResolveFlightCalibration(
      config, db.isEmpty() ? calibration::ProbeStore::DefaultPath()
                           : std::filesystem::path(db.toStdString()));
}

flight::WindProvenance MakeProvenance(const flight::FlightConfig& config,
                                      const ResolvedCalibration& calibration,
                                      const QStringList& arguments,
                                      const std::vector<std::string>& more_corrections) {
  flight::WindProvenance prov;
  prov.probe_name = calibration.probe_name;
  prov.calibration_version = calibration.version;
  prov.calibration_source = calibration.source;
  prov.corrections_applied = {"clock offsets (cross-correlation)", "anti-aliased resampling"};
  prov.corrections_applied.insert(prov.corrections_applied.end(), more_corrections.begin(),
                                  more_corrections.end());
  prov.software_version = "probecal " PROBECAL_VERSION;
  prov.flight_id = config.flight_id;
  prov.platform_name = config.platform_name;
  prov.history = CommandLine(arguments);
  return prov;
}

Status WriteWindFiles(const std::string& netcdf_path, const std::string& csv_path,
                      const flight::WindSeries& wind, const flight::WindProvenance& provenance) {
  output::NetcdfWriteOptions nc;
  nc.altitude_datum = output::AltitudeDatum::kEllipsoid;  // the INS altitude
  if (auto ok = output::WriteWindNetcdf(netcdf_path, wind, provenance, nc); !ok) return ok;
  if (csv_path.empty()) return {};
  if (auto ok = WriteFileAtomically(csv_path, output::WriteWindCsv(wind, provenance)); !ok) {
    std::error_code ignored;
    std::filesystem::remove(netcdf_path, ignored);  // nothing half-written
    return std::unexpected(ok.error().At(csv_path));
  }
  return {};
}

void AddBiasesFromOption(QCommandLineParser& parser) {
  parser.addOption(
      {QStringLiteral("biases-from"),
       QStringLiteral("Apply the bias correction stored in the library for this aircraft (its "
                      "latest record, or record ID), found on another flight by flight correct "
                      "--store."),
       QStringLiteral("AIRCRAFT[:ID]")});
}

Result<std::optional<calibration::AircraftBiasRecord>> StoredBiases(
    const QCommandLineParser& parser) {
  const QString from = parser.value(QStringLiteral("biases-from"));
  if (from.isEmpty()) return std::optional<calibration::AircraftBiasRecord>{};
  QString aircraft = from;
  std::optional<std::int64_t> id;
  if (const auto colon = from.lastIndexOf(QLatin1Char(':')); colon > 0) {
    bool ok = false;
    id = from.mid(colon + 1).toLongLong(&ok);
    if (!ok) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "--biases-from wants AIRCRAFT[:ID], not '" + from.toStdString() + "'");
    }
    aircraft = from.left(colon);
  }
  auto store = OpenStore(parser);
  if (!store) return std::unexpected(store.error());
  auto found = store->FindAircraftBias(aircraft.toStdString(), id);
  if (!found) return std::unexpected(found.error());
  return std::optional<calibration::AircraftBiasRecord>(std::move(*found));
}

std::vector<std::string> FlightInputs(const flight::FlightConfig& config) {
  std::vector<std::string> files;
  for (const std::filesystem::path* p :
       {&config.source, &config.probe_daq.file, &config.ins.file, &config.autopilot.file,
        &config.ptu.file, &config.sonic.file, &config.calibration.file,
        &config.calibration.database, &config.truth}) {
    if (!p->empty()) files.push_back(p->string());
  }
  return files;
}

flight::BiasParameters ToBiases(const calibration::AircraftBiasRecord& r) {
  flight::BiasParameters b;
  b.delta_theta_deg = r.delta_theta_deg;
  b.delta_phi_deg = r.delta_phi_deg;
  b.delta_gamma_deg = r.delta_gamma_deg;
  b.zeta = r.zeta;
  b.delta_t_s = r.delta_t_s;
  return b;
}

std::string DescribeStoredBiases(const calibration::AircraftBiasRecord& r) {
  char text[240];
  std::snprintf(text, sizeof text,
                "bias correction (paper 000) from the library: aircraft %s record %lld (flight "
                "%s; %s): dtheta %.3f deg; dphi %.3f deg; dgamma %.3f deg; zeta %.5f; dt %.4f s",
                r.aircraft.c_str(), static_cast<long long>(r.id), r.flight_id.c_str(),
                r.method.c_str(), r.delta_theta_deg, r.delta_phi_deg, r.delta_gamma_deg, r.zeta,
                r.delta_t_s);
  return text;
}

nlohmann::json StoredBiasesJson(const calibration::AircraftBiasRecord& r) {
  return {{"aircraft", r.aircraft},
          {"id", r.id},
          {"flight_id", r.flight_id},
          {"delta_theta_deg", r.delta_theta_deg},
          {"delta_phi_deg", r.delta_phi_deg},
          {"delta_gamma_deg", r.delta_gamma_deg},
          {"zeta", r.zeta},
          {"delta_t_s", r.delta_t_s}};
}

}  // namespace probecal::app
