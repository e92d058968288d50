// Stage angles of a pitch/yaw traverse <-> flow angles (alpha, beta) of the probe
// (core/flow_angles.hpp conventions). Which stage carries the other, the sign of each stage and
// its zero offset are rig-configuration choices; docs/rig.md has the drawing.
//
// Tunnel axes: x upstream (into the oncoming air), y to the right looking upstream, z down. The
// probe's velocity relative to the air is U x. A stage "pitch" angle theta > 0 raises the probe's
// nose, a stage "yaw" angle psi > 0 turns it to the right. With the yaw stage outer (it carries
// the pitch stage), the probe attitude is Rz(psi) Ry(theta), and in probe axes
//     [u, v, w] = U [cos(theta) cos(psi), -sin(psi), sin(theta) cos(psi)]
//     => alpha = theta,  tan(beta) = -tan(psi) / cos(theta).
// With the pitch stage outer, Ry(theta) Rz(psi):
//     [u, v, w] = U [cos(theta) cos(psi), -cos(theta) sin(psi), sin(theta)]
//     => beta = -psi,    tan(alpha) = tan(theta) / cos(psi).
// theta = pitch_sign * (pitch_stage - pitch_zero), psi = yaw_sign * (yaw_stage - yaw_zero).
#pragma once

#include <string_view>

#include "probecal/core/error.hpp"
#include "probecal/core/flow_angles.hpp"

namespace probecal::traverse {

enum class StageOrder { kYawOuter, kPitchOuter };
std::string_view ToString(StageOrder order);  // "yaw-outer" | "pitch-outer"
Result<StageOrder> ParseStageOrder(std::string_view text);

struct StageAngles {
  double pitch_deg = 0.0;  // as the pitch stage reads
  double yaw_deg = 0.0;
};

struct TraverseKinematics {
  StageOrder order = StageOrder::kYawOuter;
  double pitch_sign = 1.0;  // +1 or -1
  double yaw_sign = 1.0;
  double pitch_zero_deg = 0.0;  // stage reading at which the probe nose is level
  double yaw_zero_deg = 0.0;    // stage reading at which the probe points upstream

  [[nodiscard]] Status Validate() const;
  [[nodiscard]] FlowAngles FlowFromStage(const StageAngles& stage) const;
  // Exact inverse of FlowFromStage for |alpha|, |beta| < 90 deg.
  [[nodiscard]] StageAngles StageFromFlow(const FlowAngles& flow) const;
};

}  // namespace probecal::traverse
