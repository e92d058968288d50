// The two-axis pitch/yaw traverse: a MotionController, a pitch and a yaw Axis, and the
// kinematics that turn stage angles into the flow angles of the probe. Safety rules:
//  - no move before both axes are homed;
//  - a fault of any kind (limit hit, stall, lost or garbled reply, controller reset, disconnect)
//    stops both axes, marks both unhomed (their step counts can no longer be trusted) and is
//    returned once, with the port named; later moves are refused until the traverse is homed;
//  - Stop requests (std::stop_token) decelerate the move in progress; with the emergency stop
//    latched they kill it (see emergency_stop.hpp), and KillForEmergencyStop kills the motors
//    of a traverse standing still;
//  - a refused move gives the first reason that applies: the emergency stop latched, then a
//    halt after a fault, then the axes not homed.
// Axes move one after the other (pitch, then yaw), so a fault always concerns one known move.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <stop_token>

#include "probecal/core/clock.hpp"
#include "probecal/core/error.hpp"
#include "probecal/traverse/axis.hpp"
#include "probecal/traverse/emergency_stop.hpp"
#include "probecal/traverse/motion_controller.hpp"
#include "probecal/traverse/traverse_kinematics.hpp"

namespace probecal::traverse {

struct TraverseConfig {
  AxisConfig pitch;
  AxisConfig yaw;
  TraverseKinematics kinematics;

  [[nodiscard]] Status Validate() const;
};

struct TraverseStatus {
  AxisStatus pitch;
  AxisStatus yaw;
  FlowAngles flow;      // of the probe at the current stage angles (unknown unless both homed)
  bool halted = false;  // a fault happened; home to continue

  [[nodiscard]] bool positions_known() const { return pitch.homed && yaw.homed; }
};

class PitchYawTraverse {
 public:
  PitchYawTraverse(std::unique_ptr<MotionController> controller, TraverseConfig config,
                   std::shared_ptr<Clock> clock);
  PitchYawTraverse(const PitchYawTraverse&) = delete;  // the axes' observers point here
  PitchYawTraverse& operator=(const PitchYawTraverse&) = delete;

  Status Connect();
  // Reference run of both axes (pitch, then yaw); clears a halt.
  Status Home(std::stop_token stop = {});
  // Both targets are checked before either axis moves; `reach` as Axis::MoveTo (jogs pass
  // kRetreat).
  Status MoveToStage(const StageAngles& stage, std::stop_token stop = {},
                     Axis::Reach reach = Axis::Reach::kInside);
  // Moves so that the probe sees (alpha, beta), in degrees.
  Status MoveToFlow(double alpha_deg, double beta_deg, std::stop_token stop = {});
  // Decelerating stop of both axes (for a traverse left moving; moves in progress on this object
  // are stopped through their stop_token).
  Status Stop();
  // The operator's emergency stop (emergency_stop.hpp): while latched, a move in progress is
  // killed at its next poll and new moves are refused; afterwards both axes need homing.
  void SetEmergencyStop(std::shared_ptr<EmergencyStop> estop);
  // The press of the emergency stop at a traverse that may be standing still: the controller's
  // kill (sent whether or not anything moves), both axes unhomed, the kill time noted.
  Status KillForEmergencyStop();
  // Called at every poll of a move or a reference run (about every poll_interval_s) with both
  // axes: the one moving as just polled, the other as last seen (a move, or QueryStatus). Nothing
  // is called before both axes have been seen once. Runs on the moving thread.
  using MotionObserver = std::function<void(const TraverseStatus&)>;
  void SetMotionObserver(MotionObserver observer);
  Result<TraverseStatus> QueryStatus();

  [[nodiscard]] const TraverseConfig& config() const { return config_; }
  [[nodiscard]] std::string_view port() const { return controller_->port(); }
  [[nodiscard]] bool halted() const { return halt_.has_value(); }

 private:
  // Applies the fault rules to the outcome of an operation.
  Status Guard(Status outcome);
  // The first reason a move or reference run may not start (emergency stop, then halt).
  Status RefuseIfEmergencyStopped() const;
  Status RefuseIfHalted() const;
  // Records an axis' status and passes both to the observer.
  void Observe(const AxisStatus& status, bool is_pitch);
  [[nodiscard]] TraverseStatus Compose(const AxisStatus& pitch, const AxisStatus& yaw) const;

  std::unique_ptr<MotionController> controller_;
  TraverseConfig config_;
  std::shared_ptr<Clock> clock_;
  Axis pitch_;
  Axis yaw_;
  std::optional<Error> halt_;
  std::shared_ptr<EmergencyStop> estop_;
  MotionObserver observer_;
  std::optional<AxisStatus> last_pitch_;
  std::optional<AxisStatus> last_yaw_;
};

}  // namespace probecal::traverse
