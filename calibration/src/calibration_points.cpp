#include "probecal/calibration/calibration_points.hpp"

#include "probecal/core/flow_angles.hpp"
#include "probecal/core/units.hpp"

namespace probecal::calibration {

PressureSeries CalibrationPoints::Series() const {
  PressureSeries s;
  s.centre = centre;
  s.right = right;
  s.left = left;
  s.down = down;
  s.up = up;
  s.reference_pressure = reference_abs;
  s.temperature_k = temperature_k;
  s.relative_humidity = relative_humidity;
  return s;
}

std::vector<double> CalibrationPoints::DynamicPressure() const {
  std::vector<double> q(size());
  for (std::size_t i = 0; i < size(); ++i) q[i] = total_pressure[i] - static_pressure[i];
  return q;
}

CalibrationPoints CalibrationPoints::WithMaxCone(double max_cone_deg) const {
  std::vector<bool> keep(size());
  for (std::size_t i = 0; i < size(); ++i) keep[i] = cone_deg[i] <= max_cone_deg;
  return Where(keep);
}

CalibrationPoints CalibrationPoints::Where(const std::vector<bool>& keep) const {
  CalibrationPoints out;
  for (std::size_t i = 0; i < size() && i < keep.size(); ++i) {
    if (!keep[i]) continue;
    out.alpha_deg.push_back(alpha_deg[i]);
    out.beta_deg.push_back(beta_deg[i]);
    out.cone_deg.push_back(cone_deg[i]);
    out.roll_deg.push_back(roll_deg[i]);
    out.centre.push_back(centre[i]);
    out.right.push_back(right[i]);
    out.left.push_back(left[i]);
    out.down.push_back(down[i]);
    out.up.push_back(up[i]);
    out.total_pressure.push_back(total_pressure[i]);
    out.static_pressure.push_back(static_pressure[i]);
    out.reference_abs.push_back(reference_abs[i]);
    out.temperature_k.push_back(temperature_k[i]);
    out.relative_humidity.push_back(relative_humidity[i]);
    out.source_line.push_back(source_line[i]);
  }
  return out;
}

CalibrationPoints PointsFromPcf(const std::vector<PcfPoint>& points, const PortMap& ports) {
  CalibrationPoints out;
  for (const PcfPoint& p : points) {
    const FlowAngles a =
        FlowAnglesFromConeRoll(ConeRoll{units::DegToRad(p.cone_deg), units::DegToRad(p.roll_deg)});
    out.alpha_deg.push_back(units::RadToDeg(a.alpha_rad));
    out.beta_deg.push_back(units::RadToDeg(a.beta_rad));
    out.cone_deg.push_back(p.cone_deg);
    out.roll_deg.push_back(p.roll_deg);
    out.centre.push_back(p.port_pa[ports.centre - 1]);
    out.right.push_back(p.port_pa[ports.right - 1]);
    out.left.push_back(p.port_pa[ports.left - 1]);
    out.down.push_back(p.port_pa[ports.down - 1]);
    out.up.push_back(p.port_pa[ports.up - 1]);
    // Gauge against the free-jet static: P0 = Pt, Ps = 0, reference = Ps (absolute).
    out.total_pressure.push_back(p.total_pa);
    out.static_pressure.push_back(0.0);
    out.reference_abs.push_back(p.static_abs_pa);
    out.temperature_k.push_back(p.temperature_k);
    out.relative_humidity.push_back(0.0);
    out.source_line.push_back(p.line);
  }
  return out;
}

SpeedData SpeedDataFromPcf(const PcfFile& file, const PortMap& ports) {
  SpeedData d;
  d.source = file.source;
  d.mach_nominal = file.mach_nominal;
  d.fit = PointsFromPcf(file.calibration, ports);
  d.validation = PointsFromPcf(file.validation, ports);
  return d;
}

ProbeDescription ProbeFromPcf(const PcfFile& file) {
  ProbeDescription probe;
  probe.serial = file.serial;
  probe.model = file.facility == "APL" ? "Aeroprobe five-hole probe" : "five-hole probe";
  probe.hole_count = 5;
  probe.ports = PortMap::AeroprobeStandard();
  if (file.ports < 6) probe.ports.body_static.reset();
  probe.port_numbering = file.port_numbering.empty() ? "AP Standard" : file.port_numbering;
  probe.notes = "from PCF " + file.source + (file.date.empty() ? "" : ", calibrated " + file.date);
  return probe;
}

}  // namespace probecal::calibration
