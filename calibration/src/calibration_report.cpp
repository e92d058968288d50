#include "probecal/calibration/calibration_report.hpp"

#include <string>

namespace probecal::calibration {

Result<CalibrationReportData> LoadCalibrationReport(ProbeStore& store, std::string_view probe,
                                                    std::optional<int> version) {
  CalibrationReportData d;
  auto p = store.FindProbe(probe);
  if (!p) return std::unexpected(p.error());
  d.probe = *p;
  auto record = store.GetCalibration(p->id, version);
  if (!record) return std::unexpected(record.error());
  d.record = *record;
  const std::string where =
      "probe " + p->name + " calibration version " + std::to_string(record->version);
  auto doc = ParseCalibrationJson(record->document_json, where);
  if (!doc) return std::unexpected(doc.error());
  d.document = std::move(*doc);
  for (const std::int64_t id : record->sweep_ids) {
    auto s = store.GetSweep(id);
    if (!s) return std::unexpected(s.error());
    d.sweeps.push_back(*s);
    auto points = store.LoadPoints(id);
    if (!points) return std::unexpected(points.error());
    d.points.insert(d.points.end(), points->begin(), points->end());
  }
  return d;
}

}  // namespace probecal::calibration
