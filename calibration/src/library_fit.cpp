#include "probecal/calibration/library_fit.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include <nlohmann/json.hpp>

#include "probecal/calibration/sweep_fit_data.hpp"

namespace probecal::calibration {
namespace {

void AppendPoints(CalibrationPoints& to, const CalibrationPoints& from) {
  auto cat = [](auto& a, const auto& b) { a.insert(a.end(), b.begin(), b.end()); };
  cat(to.alpha_deg, from.alpha_deg), cat(to.beta_deg, from.beta_deg);
  cat(to.cone_deg, from.cone_deg), cat(to.roll_deg, from.roll_deg);
  cat(to.centre, from.centre), cat(to.right, from.right), cat(to.left, from.left);
  cat(to.down, from.down), cat(to.up, from.up);
  cat(to.total_pressure, from.total_pressure), cat(to.static_pressure, from.static_pressure);
  cat(to.reference_abs, from.reference_abs), cat(to.temperature_k, from.temperature_k);
  cat(to.relative_humidity, from.relative_humidity), cat(to.source_line, from.source_line);
}

// The nominal Mach an imported file states (its conditions' "pcf.mach_nominal"); empty for rig
// sweeps (their points' mean Mach is their nominal) and for sweeps stored without one.
std::optional<double> StatedMachNominal(const SweepRecord& sweep) {
  const auto j = nlohmann::json::parse(sweep.conditions_json, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return std::nullopt;
  const auto pcf = j.find("pcf");
  if (pcf == j.end() || !pcf->is_object()) return std::nullopt;
  const auto m = pcf->find("mach_nominal");
  if (m == pcf->end() || !m->is_number()) return std::nullopt;
  const double v = m->get<double>();
  if (!std::isfinite(v) || !(v > 0.0)) return std::nullopt;
  return v;
}

}  // namespace

Result<LibraryFitInput> GatherSweepsForFit(ProbeStore& store, std::string_view probe_name,
                                           const std::vector<std::int64_t>& sweep_ids) {
  LibraryFitInput in;
  auto probe = store.FindProbe(probe_name);
  if (!probe) return std::unexpected(probe.error());
  in.probe = *probe;
  auto sweeps = store.ListSweeps(probe->id);
  if (!sweeps) return std::unexpected(sweeps.error());
  std::vector<SweepRecord> chosen;
  for (const auto& s : *sweeps) {
    const bool named = std::find(sweep_ids.begin(), sweep_ids.end(), s.id) != sweep_ids.end();
    if (sweep_ids.empty() ? s.status == SweepStatus::kComplete : named) chosen.push_back(s);
  }
  for (const std::int64_t id : sweep_ids) {
    const bool found =
        std::any_of(chosen.begin(), chosen.end(), [&](const auto& s) { return s.id == id; });
    if (!found) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "probe " + probe->name + " has no sweep " + std::to_string(id));
    }
  }
  if (chosen.empty()) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "probe " + probe->name + " has no complete sweep to fit");
  }
  in.description.serial = probe->serial.empty() ? probe->name : probe->serial;
  in.description.model = "five-hole probe " + probe->name;
  in.description.ports = PortMap::AeroprobeStandard();
  in.description.notes = probe->notes;
  std::map<long, SpeedData> by_mach;
  std::map<long, std::vector<PointScatter>> scatter_by_mach;
  for (const auto& s : chosen) {
    auto points = store.LoadPoints(s.id);
    if (!points) return std::unexpected(points.error());
    int skipped = 0;
    std::vector<PointScatter> scatter;
    SpeedData d = SpeedDataFromSweep(*points, in.description.ports,
                                     "sweep " + std::to_string(s.id) + " (" + s.source + ")",
                                     &skipped, &scatter);
    if (const auto stated = StatedMachNominal(s)) d.mach_nominal = *stated;
    if (skipped > 0) {
      in.notes.push_back("sweep " + std::to_string(s.id) + ": " + std::to_string(skipped) +
                         " points without complete pressures skipped");
    }
    const long key = std::lround(d.mach_nominal / 0.005);
    auto& sc = scatter_by_mach[key];
    sc.insert(sc.end(), scatter.begin(), scatter.end());
    auto [it, fresh] = by_mach.try_emplace(key, d);
    if (!fresh) {
      AppendPoints(it->second.fit, d.fit);
      AppendPoints(it->second.validation, d.validation);
      it->second.source += " + " + d.source;
    }
    in.sweep_ids.push_back(s.id);
    in.sources.push_back(store.path().string() + "#sweep=" + std::to_string(s.id));
  }
  for (auto& [key, d] : by_mach) {
    in.speeds.push_back(std::move(d));
    in.scatter.push_back(std::move(scatter_by_mach[key]));
  }
  return in;
}

}  // namespace probecal::calibration
