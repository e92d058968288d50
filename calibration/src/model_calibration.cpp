// Calibration of a model probe on a pitch/yaw grid (model_calibration.hpp).
#include "probecal/calibration/model_calibration.hpp"

#include <cmath>

#include "probecal/core/atmosphere.hpp"
#include "probecal/core/flow_angles.hpp"

namespace probecal::calibration {
namespace {

void AddPoint(const HolePressureModel& model, double alpha_deg, double beta_deg, double q,
              const ModelCalibrationOptions& o, CalibrationPoints& pts) {
  const HolePressures p = model(alpha_deg, beta_deg, q);
  const FlowAngles angles{alpha_deg * M_PI / 180.0, beta_deg * M_PI / 180.0};
  const ConeRoll cr = ConeRollFromFlowAngles(angles);
  pts.alpha_deg.push_back(alpha_deg);
  pts.beta_deg.push_back(beta_deg);
  pts.cone_deg.push_back(cr.cone_rad * 180.0 / M_PI);
  pts.roll_deg.push_back(cr.roll_rad * 180.0 / M_PI);
  pts.centre.push_back(p.centre);
  pts.right.push_back(p.right);
  pts.left.push_back(p.left);
  pts.down.push_back(p.down);
  pts.up.push_back(p.up);
  pts.total_pressure.push_back(q);
  pts.static_pressure.push_back(0.0);
  pts.reference_abs.push_back(o.static_pressure_pa);
  pts.temperature_k.push_back(o.temperature_k);
  pts.relative_humidity.push_back(o.relative_humidity_pct);
  pts.source_line.push_back(0);
}

}  // namespace

Status ModelCalibrationOptions::Validate() const {
  if (!(max_angle_deg > 0.0 && max_angle_deg <= 45.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "model calibration: max_angle_deg in (0, 45]");
  }
  if (!(step_deg > 0.0 && step_deg <= max_angle_deg)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "model calibration: step_deg in (0, max_angle_deg]");
  }
  if (speeds_m_s.empty()) {
    return MakeError(ErrorCode::kInvalidArgument, "model calibration: no speeds");
  }
  for (double v : speeds_m_s) {
    if (!(v > 1.0 && v < 150.0)) {
      return MakeError(ErrorCode::kInvalidArgument, "model calibration: speeds within 1..150 m/s");
    }
  }
  if (!(static_pressure_pa > 1e4 && temperature_k > 150.0 && relative_humidity_pct >= 0.0 &&
        relative_humidity_pct <= 100.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "model calibration: implausible conditions");
  }
  return fit.Validate();
}

Result<FitResult> CalibrateProbeModel(const HolePressureModel& model,
                                      const ModelCalibrationOptions& o,
                                      ProbeDescription* probe_out) {
  if (!model) return MakeError(ErrorCode::kInvalidArgument, "model calibration: no model");
  if (auto ok = o.Validate(); !ok) return std::unexpected(ok.error());
  ProbeDescription probe;
  probe.serial = o.serial;
  probe.model = "model probe";
  probe.port_numbering = "probecal roles";
  probe.tip.shape = TipShape::kHemispherical;
  const double rho =
      atmosphere::MoistAirDensity(o.static_pressure_pa, o.temperature_k, o.relative_humidity_pct);
  const int n = static_cast<int>(std::floor(o.max_angle_deg / o.step_deg + 1e-9));
  std::vector<SpeedData> speeds;
  for (double v : o.speeds_m_s) {
    const double q = 0.5 * rho * v * v;
    SpeedData s;
    s.source = "model at " + std::to_string(v) + " m/s";
    const double sound = std::sqrt(atmosphere::kHeatCapacityRatio * o.static_pressure_pa / rho);
    s.mach_nominal = v / sound;
    for (int i = -n; i <= n; ++i) {
      for (int j = -n; j <= n; ++j) {
        AddPoint(model, i * o.step_deg, j * o.step_deg, q, o, s.fit);
        if (i < n && j < n) {
          AddPoint(model, (i + 0.5) * o.step_deg, (j + 0.5) * o.step_deg, q, o, s.validation);
        }
      }
    }
    speeds.push_back(std::move(s));
  }
  if (probe_out) *probe_out = probe;
  FitOptions fit = o.fit;
  fit.validation_max_cone_deg = std::max(fit.validation_max_cone_deg, o.max_angle_deg);
  return FitProbeCalibration(probe, speeds, fit);
}

}  // namespace probecal::calibration
