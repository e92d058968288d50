// Calibration (or validation) points of one speed in the form the fit and the validation use:
// structure of arrays, SI units, hole pressures by role, true flow angles in our convention.
// Built from any source (PCF files now, sweep databases later).
#pragma once

#include <string>
#include <vector>

#include "probecal/calibration/pcf_reader.hpp"
#include "probecal/core/apply_calibration.hpp"
#include "probecal/core/probe.hpp"
#include "probecal/core/validation.hpp"

namespace probecal::calibration {

struct CalibrationPoints {
  std::vector<double> alpha_deg, beta_deg, cone_deg, roll_deg;  // truth
  std::vector<double> centre, right, left, down, up;            // Pa, against the reference
  std::vector<double> total_pressure;                           // P0, Pa against the reference
  std::vector<double> static_pressure;  // Ps, Pa against the reference (0 when it *is* Ps)
  std::vector<double> reference_abs;    // absolute pressure of the reference, Pa
  std::vector<double> temperature_k;
  std::vector<double> relative_humidity;  // percent
  std::vector<std::int64_t> source_line;  // for messages; 0 when not from a file

  [[nodiscard]] std::size_t size() const { return alpha_deg.size(); }
  [[nodiscard]] PressureSeries Series() const;
  [[nodiscard]] std::vector<double> DynamicPressure() const;  // P0 - Ps
  // Keeps points with cone <= max_cone_deg.
  [[nodiscard]] CalibrationPoints WithMaxCone(double max_cone_deg) const;
  // Keeps the points i with keep[i].
  [[nodiscard]] CalibrationPoints Where(const std::vector<bool>& keep) const;
};

CalibrationPoints PointsFromPcf(const std::vector<PcfPoint>& points, const PortMap& ports);

// One speed of one probe: fit points, validation points and where they came from.
struct SpeedData {
  std::string source;  // file name
  double mach_nominal = 0.0;
  CalibrationPoints fit;
  CalibrationPoints validation;
};

SpeedData SpeedDataFromPcf(const PcfFile& file, const PortMap& ports);

// Probe description for an Aeroprobe PCF file (AP Standard ports, serial from the header).
ProbeDescription ProbeFromPcf(const PcfFile& file);

}  // namespace probecal::calibration
