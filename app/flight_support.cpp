// The calibration a flight configuration names (flight_support.hpp).
#include "flight_support.hpp"

#include <cmath>
#include <filesystem>

#include "probecal/core/file_io.hpp"
#include "probecal/core/output/wind_csv.hpp"
#include "probecal/core/output/wind_netcdf.hpp"

#include "store_support.hpp"

namespace probecal::app {

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

Result<ResolvedCalibration> ResolveCalibration(const flight::FlightConfig& config,
                                               const QCommandLineParser& parser) {
  ResolvedCalibration r;
  const flight::CalibrationSource& c = config.calibration;
  if (!c.FromDatabase()) {
    auto doc = calibration::ReadCalibrationFile(c.file);
    if (!doc) return std::unexpected(doc.error());
    r.document = std::move(*doc);
    r.probe_name = r.document.calibration.probe.serial;
    r.version = "file";
    r.source = c.file.string();
    return r;
  }
  auto store = c.database.empty() ? OpenStore(parser) : calibration::ProbeStore::Open(c.database);
  if (!store) return std::unexpected(store.error());
  auto probe = store->FindProbe(c.probe);
  if (!probe) return std::unexpected(probe.error().At(config.source.string()));
  std::optional<int> version;
  if (c.version > 0) version = c.version;
  auto record = store->GetCalibration(probe->id, version);
  if (!record) return std::unexpected(record.error());
  const std::string where =
      store->path().string() + "#" + c.probe + "/v" + std::to_string(record->version);
  auto doc = calibration::ParseCalibrationJson(record->document_json, where);
  if (!doc) return std::unexpected(doc.error());
  r.document = std::move(*doc);
  r.probe_name = c.probe;
  r.version = std::to_string(record->version);
  r.source = "database:" + where;
  return r;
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
  prov.history = arguments.join(QLatin1Char(' ')).toStdString();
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

}  // namespace probecal::app
