#include "synthetic_probe.hpp"

#include "hemisphere_probe_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "probecal/core/atmosphere.hpp"
#include "probecal/core/flow_angles.hpp"
#include "probecal/core/surface_fit.hpp"
#include "probecal/core/units.hpp"

namespace probecal::bench {
namespace {

constexpr double kAmbientPressure = 101325.0;   // Pa, absolute static pressure of the tunnel
constexpr double kAmbientTemperature = 288.15;  // K

}  // namespace

double UniformSigned(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-52 - 1.0;
}

HolePressures SphereProbe(double alpha_deg, double beta_deg, double ps, double q, double noise_pa,
                          std::uint64_t& state) {
  static const testmodel::HemisphereProbe probe(45.0);
  HolePressures p = probe.PressuresDeg(alpha_deg, beta_deg, q, ps);
  for (double* hole : {&p.centre, &p.right, &p.left, &p.down, &p.up}) {
    *hole += noise_pa * UniformSigned(state);
  }
  return p;
}

FitTable SphereFitTable(double half_span_deg, double step_deg, double q, std::uint64_t seed) {
  const int steps = static_cast<int>(std::lround(2.0 * half_span_deg / step_deg)) + 1;
  const auto n = static_cast<Eigen::Index>(steps) * steps;
  FitTable t;
  t.targets.resize(n, kSurfaceOutputCount);
  std::uint64_t state = seed;
  const double ps = 0.0;  // gauge against the free-jet static
  Eigen::Index r = 0;
  for (int ia = 0; ia < steps; ++ia) {
    for (int ib = 0; ib < steps; ++ib, ++r) {
      const double alpha = -half_span_deg + ia * step_deg;
      const double beta = -half_span_deg + ib * step_deg;
      const HolePressures hp = SphereProbe(alpha, beta, ps, q, 1e-3 * q, state);
      const ProbeCoefficients c = ComputeCoefficients(CoefficientDefinition::kTreasterYocum, hp);
      t.x.push_back(c.cp_yaw);
      t.y.push_back(c.cp_pitch);
      t.targets(r, 0) = alpha;
      t.targets(r, 1) = beta;
      t.targets(r, 2) = CpTotal(c, hp.centre, ps + q);
      t.targets(r, 3) = CpStatic(c, ps);
      const ConeRoll cr =
          ConeRollFromFlowAngles(FlowAngles{units::DegToRad(alpha), units::DegToRad(beta)});
      t.max_cone_deg = std::max(t.max_cone_deg, units::RadToDeg(cr.cone_rad));
    }
  }
  return t;
}

ProbeCalibration SphereCalibration(int order, const std::vector<double>& q_per_speed) {
  ProbeCalibration cal;
  cal.probe.serial = "sphere";
  for (std::size_t k = 0; k < q_per_speed.size(); ++k) {
    const double q = q_per_speed[k];
    const FitTable t = SphereFitTable(18.0, 1.0, q, 0x51de + k);
    const SurfaceSamples samples{t.x, t.y, &t.targets};
    const InputScaling scaling = InputScaling::FromData(t.x, t.y);
    const int orders[kSurfaceOutputCount] = {order, order, order, order};
    auto surfaces = FitPolynomialSurfaces(samples, scaling, orders);
    if (!surfaces) throw std::runtime_error(surfaces.error().ToString());
    SpeedCalibration s;
    for (int j = 0; j < kSurfaceOutputCount; ++j) s.surfaces[j] = (*surfaces)[j];
    s.max_cone_deg = t.max_cone_deg;
    s.n_fit = static_cast<int>(t.x.size());
    FlowConditions& c = s.conditions;
    c.dynamic_pressure_pa = q;
    c.static_pressure_pa = kAmbientPressure;
    c.temperature_k = kAmbientTemperature;
    c.relative_humidity_pct = 40.0;
    c.density_kg_m3 = atmosphere::MoistAirDensity(kAmbientPressure, kAmbientTemperature, 40.0);
    c.mach = atmosphere::MachFromDynamicPressure(q, kAmbientPressure);
    c.mach_nominal = c.mach;
    c.speed_m_s = atmosphere::AirspeedFromDynamicPressure(q, kAmbientPressure, c.density_kg_m3);
    cal.speeds.push_back(std::move(s));
  }
  cal.SortSpeeds();
  if (auto ok = cal.Validate(); !ok) throw std::runtime_error(ok.error().ToString());
  return cal;
}

PressureColumns SpherePressures(std::size_t n, double q_mean, std::uint64_t seed) {
  PressureColumns p;
  std::uint64_t state = seed;
  for (auto* column : {&p.centre, &p.right, &p.left, &p.down, &p.up}) column->reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double alpha = 16.0 * UniformSigned(state);
    const double beta = 16.0 * UniformSigned(state);
    const double q = q_mean * (1.0 + 0.2 * UniformSigned(state));
    const double ps = 20.0 * UniformSigned(state);  // static against the reference port
    p.Add(SphereProbe(alpha, beta, ps, q, 1e-3 * q_mean, state));
  }
  return p;
}

}  // namespace probecal::bench
