// Synthetic five-hole probe for the benchmarks: the potential-flow hemisphere of the tests
// (tests/support/hemisphere_probe_model.hpp, side holes 45 deg off the axis) plus a small
// deterministic noise for the transducers. Gives realistic hole pressures, fit tables and
// calibrations without any file.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "hemisphere_probe_model.hpp"
#include "probecal/core/apply_calibration.hpp"
#include "probecal/core/probe_calibration.hpp"

namespace probecal::bench {

// Hole pressures (Pa, against the reference) of the sphere probe at alpha, beta (deg), with a
// uniform noise of +-noise_pa on every hole drawn from `state`.
HolePressures SphereProbe(double alpha_deg, double beta_deg, double ps, double q, double noise_pa,
                          std::uint64_t& state);

// Uniform in [-1, 1) (splitmix64, identical on every platform).
double UniformSigned(std::uint64_t& state);

// Fit inputs (Cp_yaw, Cp_pitch) and targets (alpha, beta, Cp_total, Cp_static) on a square
// alpha x beta grid of +-half_span_deg in step_deg steps, as calibration/src/fit.cpp builds them.
struct FitTable {
  std::vector<double> x, y;
  Eigen::MatrixXd targets;
  double max_cone_deg = 0.0;
};
FitTable SphereFitTable(double half_span_deg, double step_deg, double q, std::uint64_t seed);

// Single-speed polynomial calibration of the sphere probe with all four surfaces at `order`, at
// dynamic pressure q (Pa). Several q give a multi-speed calibration (ascending Mach).
ProbeCalibration SphereCalibration(int order, const std::vector<double>& q_per_speed);

// n samples of hole pressures in flight: random angles within +-16 deg, q around q_mean (+-20%).
using testmodel::PressureColumns;
PressureColumns SpherePressures(std::size_t n, double q_mean, std::uint64_t seed);

}  // namespace probecal::bench
