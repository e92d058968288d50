#include "probecal/traverse/traverse_kinematics.hpp"

#include <cmath>
#include <string>

#include "probecal/core/units.hpp"

namespace probecal::traverse {

std::string_view ToString(StageOrder order) {
  return order == StageOrder::kPitchOuter ? "pitch-outer" : "yaw-outer";
}

Result<StageOrder> ParseStageOrder(std::string_view text) {
  if (text == "yaw-outer") return StageOrder::kYawOuter;
  if (text == "pitch-outer") return StageOrder::kPitchOuter;
  return MakeError(ErrorCode::kInvalidArgument,
                   "stage order '" + std::string(text) + "' (expected yaw-outer or pitch-outer)");
}

Status TraverseKinematics::Validate() const {
  if (std::abs(pitch_sign) != 1.0 || std::abs(yaw_sign) != 1.0) {
    return MakeError(ErrorCode::kInvalidArgument, "stage signs must be +1 or -1");
  }
  if (!std::isfinite(pitch_zero_deg) || !std::isfinite(yaw_zero_deg)) {
    return MakeError(ErrorCode::kInvalidArgument, "stage zero offsets must be finite");
  }
  return {};
}

FlowAngles TraverseKinematics::FlowFromStage(const StageAngles& stage) const {
  const double theta = units::DegToRad(pitch_sign * (stage.pitch_deg - pitch_zero_deg));
  const double psi = units::DegToRad(yaw_sign * (stage.yaw_deg - yaw_zero_deg));
  if (order == StageOrder::kYawOuter) {
    return FlowAngles{theta, std::atan2(-std::sin(psi), std::cos(theta) * std::cos(psi))};
  }
  return FlowAngles{std::atan2(std::sin(theta), std::cos(theta) * std::cos(psi)), -psi};
}

StageAngles TraverseKinematics::StageFromFlow(const FlowAngles& flow) const {
  double theta = 0.0, psi = 0.0;
  if (order == StageOrder::kYawOuter) {
    theta = flow.alpha_rad;
    psi = std::atan(-std::tan(flow.beta_rad) * std::cos(theta));
  } else {
    psi = -flow.beta_rad;
    theta = std::atan(std::tan(flow.alpha_rad) * std::cos(psi));
  }
  return StageAngles{pitch_zero_deg + pitch_sign * units::RadToDeg(theta),
                     yaw_zero_deg + yaw_sign * units::RadToDeg(psi)};
}

}  // namespace probecal::traverse
