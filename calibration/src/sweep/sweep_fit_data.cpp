// Sweep points to fit input, and the drift of the reference re-visits.
#include "probecal/calibration/sweep_fit_data.hpp"

#include <algorithm>
#include <cmath>

#include "probecal/core/flow_angles.hpp"
#include "probecal/core/units.hpp"

namespace probecal::calibration {
namespace {

using traverse::ChannelRole;

const ChannelStatistics& Ch(const SweepPoint& p, ChannelRole r) {
  return p.channels[static_cast<std::size_t>(r)];
}
double Hole(const SweepPoint& p, int hole) {
  return p.channels[static_cast<std::size_t>(hole - 1)].mean;
}

bool Usable(const SweepPoint& p, const PortMap& m) {
  for (int h : {m.centre, m.right, m.left, m.down, m.up}) {
    if (!(h >= 1 && h <= 5) || !std::isfinite(Hole(p, h))) return false;
  }
  const bool q =
      std::isfinite(p.tunnel.dynamic_pa) ||
      (Ch(p, ChannelRole::kTotal).n > 0 && std::isfinite(Ch(p, ChannelRole::kTotal).mean));
  return q && std::isfinite(p.alpha_deg) && std::isfinite(p.beta_deg);
}

void Add(CalibrationPoints& c, const SweepPoint& p, const PortMap& m) {
  c.alpha_deg.push_back(p.alpha_deg);
  c.beta_deg.push_back(p.beta_deg);
  const ConeRoll cr =
      ConeRollFromFlowAngles(FlowAngles{units::DegToRad(p.alpha_deg), units::DegToRad(p.beta_deg)});
  c.cone_deg.push_back(units::RadToDeg(cr.cone_rad));
  c.roll_deg.push_back(units::RadToDeg(cr.roll_rad));
  c.centre.push_back(Hole(p, m.centre));
  c.right.push_back(Hole(p, m.right));
  c.left.push_back(Hole(p, m.left));
  c.down.push_back(Hole(p, m.down));
  c.up.push_back(Hole(p, m.up));
  const ChannelStatistics& st = Ch(p, ChannelRole::kStatic);
  const ChannelStatistics& tot = Ch(p, ChannelRole::kTotal);
  const double ps = st.n > 0 && std::isfinite(st.mean) ? st.mean : 0.0;
  const double p0 = tot.n > 0 && std::isfinite(tot.mean) ? tot.mean : ps + p.tunnel.dynamic_pa;
  c.total_pressure.push_back(p0);
  c.static_pressure.push_back(ps);
  c.reference_abs.push_back(std::isfinite(p.tunnel.static_abs_pa) ? p.tunnel.static_abs_pa - ps
                                                                  : 101325.0);
  c.temperature_k.push_back(std::isfinite(p.tunnel.temperature_k) ? p.tunnel.temperature_k
                                                                  : 293.15);
  c.relative_humidity.push_back(
      std::isfinite(p.tunnel.relative_humidity) ? 100.0 * p.tunnel.relative_humidity : 0.0);
  c.source_line.push_back(p.index);
}

}  // namespace

SpeedData SpeedDataFromSweep(const std::vector<SweepPoint>& points, const PortMap& ports,
                             std::string source, int* skipped,
                             std::vector<std::array<double, 6>>* fit_scatter) {
  SpeedData d;
  d.source = std::move(source);
  int bad = 0;
  double mach_sum = 0.0;
  int mach_n = 0;
  for (const SweepPoint& p : points) {
    if (p.kind == PointKind::kReference) continue;
    if (!Usable(p, ports)) {
      ++bad;
      continue;
    }
    Add(p.kind == PointKind::kValidation ? d.validation : d.fit, p, ports);
    if (fit_scatter != nullptr && p.kind != PointKind::kValidation) {
      auto sem = [&](int role) {
        const double s = p.channels[static_cast<std::size_t>(role)].sem;
        return std::isfinite(s) ? s : 0.0;
      };
      const int total = Ch(p, ChannelRole::kTotal).n > 0 ? static_cast<int>(ChannelRole::kTotal)
                                                         : static_cast<int>(ChannelRole::kDynamic);
      fit_scatter->push_back({sem(ports.centre - 1), sem(ports.right - 1), sem(ports.left - 1),
                              sem(ports.down - 1), sem(ports.up - 1), sem(total)});
    }
    if (std::isfinite(p.tunnel.mach)) {
      mach_sum += p.tunnel.mach;
      ++mach_n;
    }
  }
  d.mach_nominal = mach_n > 0 ? mach_sum / mach_n : 0.0;
  if (skipped != nullptr) *skipped = bad;
  return d;
}

ReferenceDrift DriftOfReferences(const std::vector<SweepPoint>& points, const PortMap& ports,
                                 CoefficientDefinition definition) {
  ReferenceDrift drift;
  std::optional<ProbeCoefficients> first;
  double first_q = kNaN;
  for (const SweepPoint& p : points) {
    if (p.kind != PointKind::kReference || !Usable(p, ports)) continue;
    const ProbeCoefficients c = ComputeCoefficients(
        definition, HolePressures{Hole(p, ports.centre), Hole(p, ports.right), Hole(p, ports.left),
                                  Hole(p, ports.down), Hole(p, ports.up)});
    ++drift.visits;
    if (!first) {
      first = c;
      first_q = p.tunnel.dynamic_pa;
      continue;
    }
    drift.max_cp_yaw_change = std::max(drift.max_cp_yaw_change, std::abs(c.cp_yaw - first->cp_yaw));
    drift.max_cp_pitch_change =
        std::max(drift.max_cp_pitch_change, std::abs(c.cp_pitch - first->cp_pitch));
    drift.max_q_change_fraction =
        std::max(drift.max_q_change_fraction, std::abs(p.tunnel.dynamic_pa / first_q - 1.0));
  }
  return drift;
}

}  // namespace probecal::calibration
