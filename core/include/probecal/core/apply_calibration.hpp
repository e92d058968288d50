// Apply a ProbeCalibration to measured hole pressures: coefficients -> surfaces -> alpha, beta,
// P0, Ps, q, |U| and the body-frame relative velocity [u, v, w] (flow_angles.hpp conventions).
// Vectorised over arrays (structure of arrays in and out), no allocation per sample.
//
// Pressures are in Pa against one common reference (the transducers' reference port). P0 and Ps
// come back against the same reference. The density for |U| uses the absolute static pressure
// (reference pressure + Ps when the reference is known, else the calibration's static pressure),
// the temperature and the humidity: per-sample columns first, then overrides, then the
// calibration's own conditions.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "probecal/core/error.hpp"
#include "probecal/core/probe_calibration.hpp"

namespace probecal {

struct PressureSeries {
  std::span<const double> centre, right, left, down, up;  // required, Pa
  std::span<const double> reference_pressure;  // optional: absolute pressure of the reference, Pa
  std::span<const double> temperature_k;       // optional: static air temperature
  std::span<const double> relative_humidity;   // optional: percent

  [[nodiscard]] std::size_t size() const { return centre.size(); }
};

struct AmbientOverrides {
  std::optional<double> reference_pressure_pa;
  std::optional<double> temperature_k;
  std::optional<double> relative_humidity_pct;
};

enum ApplyFlag : std::uint32_t {
  kFlagLowDenominator = 1U << 0,  // coefficient denominator < min_denominator_fraction * q
  kFlagOutsideCone = 1U << 1,     // cone angle beyond the calibrated one (+ margin)
  kFlagOutsideSpeed = 1U << 2,    // speed outside the calibrated speeds: nearest speed used
  kFlagInvalid = 1U << 3,  // non-finite input or output, denominator <= 0, or a hole or the static
                           // pressure at or below vacuum: outputs are NaN
};

struct FlowSolution {
  std::vector<double> alpha_deg, beta_deg;
  std::vector<double> total_pressure, static_pressure, dynamic_pressure;  // Pa, vs reference
  std::vector<double> static_pressure_abs;  // Pa; NaN where the reference pressure is unknown
  std::vector<double> speed;                // |U|, m/s
  std::vector<double> u, v, w;              // body components of U_r, m/s
  std::vector<std::uint32_t> flags;

  void Resize(std::size_t n);
  [[nodiscard]] std::size_t size() const { return flags.size(); }
};

struct ApplySummary {
  std::size_t samples = 0;
  std::size_t low_denominator = 0;
  std::size_t outside_cone = 0;
  std::size_t outside_speed = 0;
  std::size_t invalid = 0;
};

struct ApplyOptions {
  AmbientOverrides ambient;
};

Result<FlowSolution> ApplyCalibration(const ProbeCalibration& calibration,
                                      const PressureSeries& pressures,
                                      const ApplyOptions& options = {},
                                      ApplySummary* summary = nullptr);

// The same, into `out`: its columns are replaced by the result but keep their capacity, so a
// stream processed chunk by chunk with one FlowSolution allocates (and page-faults) only once.
// On error `out` is left empty.
Status ApplyCalibrationInto(const ProbeCalibration& calibration, const PressureSeries& pressures,
                            const ApplyOptions& options, FlowSolution& out,
                            ApplySummary* summary = nullptr);

}  // namespace probecal
