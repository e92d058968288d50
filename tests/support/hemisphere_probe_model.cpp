#include "hemisphere_probe_model.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>

#include "probecal/core/atmosphere.hpp"
#include "probecal/core/polynomial_surface.hpp"
#include "probecal/core/surface_fit.hpp"
#include "probecal/core/units.hpp"

namespace probecal::testmodel {

CalibrationPoints MakePoints(const HemisphereProbe& probe, CoefficientDefinition definition,
                             std::span<const double> alpha_deg, std::span<const double> beta_deg) {
  CalibrationPoints pts;
  const std::size_t n = alpha_deg.size();
  pts.alpha_deg.assign(alpha_deg.begin(), alpha_deg.end());
  pts.beta_deg.assign(beta_deg.begin(), beta_deg.end());
  pts.outputs.resize(static_cast<Eigen::Index>(n), kSurfaceOutputCount);
  constexpr double kQ = 1.0;
  constexpr double kPs = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const FlowAngles angles{units::DegToRad(alpha_deg[i]), units::DegToRad(beta_deg[i])};
    const HolePressures p = probe.Pressures(angles, kQ, kPs);
    const ProbeCoefficients c = ComputeCoefficients(definition, p);
    const auto r = static_cast<Eigen::Index>(i);
    pts.cp_yaw.push_back(c.cp_yaw);
    pts.cp_pitch.push_back(c.cp_pitch);
    pts.outputs(r, 0) = alpha_deg[i];
    pts.outputs(r, 1) = beta_deg[i];
    pts.outputs(r, 2) = CpTotal(c, p.centre, kPs + kQ);
    pts.outputs(r, 3) = CpStatic(c, kPs);
    pts.max_cone_deg =
        std::max(pts.max_cone_deg, units::RadToDeg(ConeRollFromFlowAngles(angles).cone_rad));
  }
  return pts;
}

CalibrationPoints MakeGridPoints(const HemisphereProbe& probe, CoefficientDefinition definition,
                                 double limit_deg, double step_deg) {
  std::vector<double> alpha, beta;
  const int steps = static_cast<int>(std::lround(2.0 * limit_deg / step_deg));
  for (int i = 0; i <= steps; ++i) {
    for (int j = 0; j <= steps; ++j) {
      alpha.push_back(-limit_deg + i * step_deg);
      beta.push_back(-limit_deg + j * step_deg);
    }
  }
  return MakePoints(probe, definition, alpha, beta);
}

FlowConditions StandardConditions(double mach) {
  FlowConditions c;
  c.mach = mach;
  c.mach_nominal = mach;
  c.static_pressure_pa = 101325.0;
  c.temperature_k = 288.15;
  c.relative_humidity_pct = 0.0;
  c.dynamic_pressure_pa = atmosphere::DynamicPressureFromMach(mach, c.static_pressure_pa);
  c.density_kg_m3 = atmosphere::MoistAirDensity(c.static_pressure_pa, c.temperature_k, 0.0);
  c.speed_m_s = atmosphere::AirspeedFromDynamicPressure(c.dynamic_pressure_pa, c.static_pressure_pa,
                                                        c.density_kg_m3);
  return c;
}

Result<SpeedCalibration> FitPolynomialSpeed(const CalibrationPoints& points,
                                            std::span<const int> orders,
                                            const FlowConditions& conditions) {
  const InputScaling scaling = InputScaling::FromData(points.cp_yaw, points.cp_pitch);
  auto surfaces = FitPolynomialSurfaces(points.Samples(), scaling, orders);
  if (!surfaces) return std::unexpected(surfaces.error());
  SpeedCalibration speed;
  speed.conditions = conditions;
  speed.SetMethod(SurfaceMethod::kPolynomial);
  for (int j = 0; j < kSurfaceOutputCount; ++j) speed.surfaces[j] = (*surfaces)[j];
  speed.max_cone_deg = points.max_cone_deg;
  speed.n_fit = static_cast<int>(points.cp_yaw.size());
  return speed;
}

namespace {

SpeedCalibration LocalSpeedFrom(LocalSurface local, const CalibrationPoints& points,
                                const FlowConditions& conditions) {
  SpeedCalibration speed;
  speed.conditions = conditions;
  speed.SetMethod(SurfaceMethod::kLocal);
  speed.local = std::make_shared<const LocalSurface>(std::move(local));
  speed.max_cone_deg = points.max_cone_deg;
  speed.n_fit = static_cast<int>(points.cp_yaw.size());
  return speed;
}

}  // namespace

Result<SpeedCalibration> FitLocalSpeed(const CalibrationPoints& points,
                                       const LocalSurfaceOptions& options,
                                       const FlowConditions& conditions) {
  const InputScaling scaling = InputScaling::FromData(points.cp_yaw, points.cp_pitch);
  auto local = LocalSurface::Build(points.Samples(), scaling, options);
  if (!local) return std::unexpected(local.error());
  return LocalSpeedFrom(std::move(*local), points, conditions);
}

Result<SpeedCalibration> LocalSpeed(const CalibrationPoints& points, LocalFitSetting setting,
                                    const FlowConditions& conditions) {
  auto local = LocalSurface::FromPoints(points.cp_yaw, points.cp_pitch, points.outputs,
                                        InputScaling::FromData(points.cp_yaw, points.cp_pitch),
                                        std::vector<LocalFitSetting>(kSurfaceOutputCount, setting));
  if (!local) return std::unexpected(local.error());
  return LocalSpeedFrom(std::move(*local), points, conditions);
}

ProbeCalibration MakeCalibration(std::vector<SpeedCalibration> speeds,
                                 CoefficientDefinition definition) {
  ProbeCalibration cal;
  cal.coefficients = definition;
  cal.speeds = std::move(speeds);
  cal.SortSpeeds();
  return cal;
}

void PressureColumns::Add(const HolePressures& p) {
  centre.push_back(p.centre);
  right.push_back(p.right);
  left.push_back(p.left);
  down.push_back(p.down);
  up.push_back(p.up);
}

PressureSeries PressureColumns::Series() const {
  PressureSeries s;
  s.centre = centre;
  s.right = right;
  s.left = left;
  s.down = down;
  s.up = up;
  return s;
}

}  // namespace probecal::testmodel
