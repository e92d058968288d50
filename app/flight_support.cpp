// The calibration a flight configuration names (flight_support.hpp).
#include "flight_support.hpp"

#include <cmath>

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

}  // namespace probecal::app
