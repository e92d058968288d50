// Sweep plan expansion into the visiting order, and the preview (points, travel, duration).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "probecal/calibration/sweep_plan.hpp"
#include "probecal/core/flow_angles.hpp"
#include "probecal/core/units.hpp"

namespace probecal::calibration {
namespace {

struct Stage {
  double pitch = 0.0, yaw = 0.0;
};

Result<std::vector<Stage>> GridPass(const SweepGrid& g, const SweepPlan& plan,
                                    const traverse::TraverseKinematics& kin) {
  std::vector<Stage> out;
  const bool serpentine = plan.order == PointOrder::kSerpentine;
  if (g.kind == SweepGrid::Kind::kPitchYaw) {
    const auto outer = plan.yaw_outer ? g.yaw.Values() : g.pitch.Values();
    const auto inner = plan.yaw_outer ? g.pitch.Values() : g.yaw.Values();
    for (std::size_t o = 0; o < outer.size(); ++o) {
      for (std::size_t k = 0; k < inner.size(); ++k) {
        const double v = inner[serpentine && o % 2 == 1 ? inner.size() - 1 - k : k];
        out.push_back(plan.yaw_outer ? Stage{v, outer[o]} : Stage{outer[o], v});
      }
    }
    return out;
  }
  std::vector<double> cones = g.cone_deg;
  std::sort(cones.begin(), cones.end());
  cones.erase(std::unique(cones.begin(), cones.end()), cones.end());
  const int rolls = std::max(1, static_cast<int>(std::lround(360.0 / g.roll_step_deg)));
  int ring = 0;
  for (double cone : cones) {
    const int n = cone == 0.0 ? 1 : rolls;
    for (int k = 0; k < n; ++k) {
      const int r = serpentine && ring % 2 == 1 ? n - 1 - k : k;
      const FlowAngles flow = FlowAnglesFromConeRoll(
          ConeRoll{units::DegToRad(cone), units::DegToRad(r * 360.0 / rolls)});
      if (!(std::abs(flow.alpha_rad) < units::DegToRad(89.0) &&
            std::abs(flow.beta_rad) < units::DegToRad(89.0))) {
        return MakeError(ErrorCode::kInvalidArgument,
                         "cone " + std::to_string(cone) + " deg is out of the traverse's reach");
      }
      const traverse::StageAngles s = kin.StageFromFlow(flow);
      out.push_back({s.pitch_deg, s.yaw_deg});
    }
    ++ring;
  }
  return out;
}

// Time of a trapezoidal (or triangular) move over `distance`.
double MoveTime(double distance, const AxisMotion& m) {
  const double d = std::abs(distance);
  if (d == 0.0) return 0.0;
  const double ramp = m.speed_deg_s * m.speed_deg_s / m.accel_deg_s2;  // accel + decel distance
  if (d <= ramp) return 2.0 * std::sqrt(d / m.accel_deg_s2);
  return 2.0 * m.speed_deg_s / m.accel_deg_s2 + (d - ramp) / m.speed_deg_s;
}

}  // namespace

Result<std::vector<PlannedPoint>> ExpandPlan(const SweepPlan& plan,
                                             const traverse::TraverseKinematics& kinematics) {
  if (auto ok = plan.Validate(); !ok) return std::unexpected(ok.error());
  auto grid = GridPass(plan.grid, plan, kinematics);
  if (!grid) return std::unexpected(grid.error());
  const traverse::StageAngles ref = kinematics.StageFromFlow(FlowAngles{0.0, 0.0});
  std::vector<PlannedPoint> out;
  int since_reference = 0;
  auto add = [&](const Stage& s, int pass, PointKind kind) {
    if (plan.reference_every > 0 && kind == PointKind::kGrid) {
      if (out.empty() || since_reference == plan.reference_every) {
        out.push_back({0, pass, PointKind::kReference, ref.pitch_deg, ref.yaw_deg});
        since_reference = 0;
      }
      ++since_reference;
    }
    out.push_back({0, pass, kind, s.pitch, s.yaw});
  };
  for (const Stage& s : *grid) add(s, 0, PointKind::kGrid);
  for (int r = 0; r < plan.repeats; ++r) {
    for (const Stage& s : *grid) add(s, 2 + r, PointKind::kGrid);
  }
  if (plan.reverse_pass) {
    for (auto it = grid->rbegin(); it != grid->rend(); ++it) add(*it, 1, PointKind::kGrid);
  }
  if (plan.validation) {
    auto v = GridPass(*plan.validation, plan, kinematics);
    if (!v) return std::unexpected(v.error());
    for (const Stage& s : *v) add(s, 0, PointKind::kValidation);
  }
  for (std::size_t i = 0; i < out.size(); ++i) out[i].index = static_cast<int>(i);
  return out;
}

SweepPreview Preview(const SweepPlan& plan, const std::vector<PlannedPoint>& points,
                     const AxisMotion& pitch, const AxisMotion& yaw) {
  SweepPreview p;
  p.points = static_cast<int>(points.size());
  double moving = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const PlannedPoint& pt = points[i];
    p.grid_points += pt.kind == PointKind::kGrid ? 1 : 0;
    p.reference_points += pt.kind == PointKind::kReference ? 1 : 0;
    p.validation_points += pt.kind == PointKind::kValidation ? 1 : 0;
    if (i == 0) continue;
    const double dp = pt.pitch_deg - points[i - 1].pitch_deg;
    const double dy = pt.yaw_deg - points[i - 1].yaw_deg;
    p.pitch_travel_deg += std::abs(dp);
    p.yaw_travel_deg += std::abs(dy);
    moving += MoveTime(dp, pitch) + MoveTime(dy, yaw);
  }
  const double settle = plan.settle.mode == SettlePolicy::Mode::kFixed
                            ? plan.settle.time_s
                            : plan.settle.time_s + 2.0 * plan.settle.window_s;
  const double dwell = plan.dwell.mode == DwellPolicy::Mode::kFixed
                           ? plan.dwell.time_s
                           : 0.5 * (plan.dwell.min_s + plan.dwell.max_s);
  const double zeros =
      (plan.zero.before ? plan.zero.time_s : 0.0) + (plan.zero.after ? plan.zero.time_s : 0.0);
  const double tunnel = plan.tunnel.window * plan.tunnel.reading_s;
  p.estimated_s = moving + p.points * (settle + dwell) + zeros + tunnel;
  return p;
}

}  // namespace probecal::calibration

namespace probecal::calibration {

Result<std::vector<PlannedPoint>> ExpandPlanForRig(const SweepPlan& plan,
                                                   const traverse::TraverseConfig& traverse) {
  auto points = ExpandPlan(plan, traverse.kinematics);
  if (!points) return points;
  const char* kinds[] = {"grid", "reference", "validation"};
  for (const PlannedPoint& p : *points) {
    for (const traverse::AxisConfig* axis : {&traverse.pitch, &traverse.yaw}) {
      const double v = axis == &traverse.pitch ? p.pitch_deg : p.yaw_deg;
      if (v < axis->min_deg || v > axis->max_deg) {
        char text[240];
        std::snprintf(text, sizeof text,
                      "plan point %d (%s, pitch %.3f, yaw %.3f deg) lies outside the %s soft "
                      "limits [%.2f, %.2f] deg of the rig",
                      p.index + 1, kinds[static_cast<int>(p.kind) % 3], p.pitch_deg, p.yaw_deg,
                      axis->name.c_str(), axis->min_deg, axis->max_deg);
        return MakeError(ErrorCode::kInvalidArgument, text);
      }
    }
  }
  return points;
}

}  // namespace probecal::calibration
