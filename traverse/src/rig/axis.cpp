#include "probecal/traverse/axis.hpp"

#include <cmath>
#include <string>
#include <utility>

namespace probecal::traverse {
namespace {

std::string Fixed(double v, int digits) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

Status AxisConfig::Validate() const {
  auto bad = [&](const std::string& what) {
    return MakeError(ErrorCode::kInvalidArgument, "axis " + name + ": " + what);
  };
  // Bounds of any pitch/yaw stage, so that every step count stays far inside 64 bits
  // (max_deg 1e308 overflowed the step arithmetic before, issue 17).
  if (motor < 1 || motor > 4) return bad("motor must be 1..4");
  if (!(steps_per_degree > 0.0 && steps_per_degree <= 1e6)) {
    return bad("steps_per_degree must lie in (0, 1e6]");
  }
  for (const auto& [v, what] : {std::pair{min_deg, "min_deg"}, std::pair{max_deg, "max_deg"},
                                std::pair{home_deg, "home_deg"}}) {
    if (!(std::abs(v) <= 360.0)) return bad(std::string(what) + " must lie in [-360, 360] deg");
  }
  if (!(min_deg < max_deg)) return bad("soft limits need min_deg < max_deg");
  if (!(speed_deg_s >= 1e-3 && speed_deg_s <= 360.0)) {
    return bad("speed_deg_s must lie in [0.001, 360]");
  }
  if (!(accel_deg_s2 >= 1e-3 && accel_deg_s2 <= 1e5)) {
    return bad("accel_deg_s2 must lie in [0.001, 1e5]");
  }
  if (!(backlash_deg >= 0.0 && backlash_deg <= 10.0))
    return bad("backlash_deg must lie in [0, 10]");
  if (!(timeout_factor >= 1.0 && timeout_factor <= 100.0) ||
      !(timeout_margin_s >= 0.0 && timeout_margin_s <= 3600.0)) {
    return bad("timeout_factor must be >= 1 and timeout_margin_s >= 0");
  }
  if (!(poll_interval_s > 0.0 && poll_interval_s <= 1.0)) return bad("poll_interval_s in (0, 1]");
  if (!(home_travel_deg > 0.0 && home_travel_deg <= 720.0)) {
    return bad("home_travel_deg must lie in (0, 720]");
  }
  return {};
}

MotorSettings AxisConfig::Motor() const {
  MotorSettings m;
  m.motor = motor;
  m.speed_steps_s = speed_deg_s * steps_per_degree;
  m.accel_steps_s2 = accel_deg_s2 * steps_per_degree;
  m.home = home_direction;
  return m;
}

Axis::Axis(AxisConfig config, MotionController& controller, std::shared_ptr<Clock> clock)
    : config_(std::move(config)), controller_(&controller), clock_(std::move(clock)) {}

std::int64_t Axis::StepsFor(double deg) const {
  return static_cast<std::int64_t>(
      std::llround((deg - config_.home_deg) * config_.steps_per_degree));
}

double Axis::DegreesFor(std::int64_t steps) const {
  return config_.home_deg + static_cast<double>(steps) / config_.steps_per_degree;
}

double Axis::PlannedSeconds(double steps) const {
  const double v = config_.speed_deg_s * config_.steps_per_degree;
  const double a = config_.accel_deg_s2 * config_.steps_per_degree;
  const double d = std::abs(steps);
  // Trapezoid (or triangle when the speed is never reached).
  return d >= v * v / a ? d / v + v / a : 2.0 * std::sqrt(d / a);
}

Error Axis::Fault(const std::string& message) const {
  return Error{ErrorCode::kIo, "axis " + config_.name + ": " + message,
               std::string(controller_->port()), 0, -1};
}

Status Axis::Configure() {
  if (auto ok = config_.Validate(); !ok) return ok;
  return controller_->Configure(config_.Motor());
}

Status Axis::Home(std::stop_token stop) {
  if (auto ok = RefuseIfEmergencyStopped(); !ok) return ok;
  homed_ = false;
  if (auto ok = controller_->Home(config_.motor); !ok) return ok;
  const double travel_steps = config_.home_travel_deg * config_.steps_per_degree;
  if (auto ok = WaitForStandstill(0, PlannedSeconds(travel_steps), 0, stop); !ok) return ok;
  auto st = controller_->QueryStatus(config_.motor);
  if (!st) return std::unexpected(st.error());
  if (!st->homed) return std::unexpected(Fault("reference run ended without the home switch"));
  homed_ = true;
  homed_at_press_ = estop_ ? estop_->presses() : 0;
  return {};
}

Status Axis::MoveTo(double deg, std::stop_token stop, Reach reach) {
  if (auto ok = RefuseIfEmergencyStopped(); !ok) return ok;
  if (!homed()) {
    return std::unexpected(Error{ErrorCode::kInvalidArgument,
                                 "axis " + config_.name + ": not homed; home before moving",
                                 std::string(controller_->port()), 0, -1});
  }
  auto st = controller_->QueryStatus(config_.motor);
  if (!st) return std::unexpected(st.error());
  // Where the axis stands already nothing moves, even beyond the soft limits (the axis a jog
  // leaves alone, still at its reference switch).
  if (StepsFor(deg) == st->position_steps) return {};
  if (auto ok = CheckTarget(deg, st->position_steps, reach); !ok) return ok;
  const std::int64_t target = StepsFor(deg);
  const std::int64_t backlash = std::llround(config_.backlash_deg * config_.steps_per_degree);
  // Approach from below: a target below the current position is first overshot downwards.
  const bool from_below = config_.approach == ApproachSide::kFromBelow;
  const bool overshoot =
      backlash > 0 && (from_below ? target < st->position_steps : target > st->position_steps);
  if (overshoot) {
    const std::int64_t via = from_below ? target - backlash : target + backlash;
    if (auto ok = MoveToSteps(via, stop); !ok) return ok;
  }
  return MoveToSteps(target, stop);
}

Status Axis::CheckTarget(double deg, std::int64_t from_steps, Reach reach) const {
  if (!std::isfinite(deg)) {
    return std::unexpected(Error{ErrorCode::kInvalidArgument,
                                 "axis " + config_.name + ": the target is not a number",
                                 std::string(controller_->port()), 0, -1});
  }
  if (StepsFor(deg) == from_steps) return {};
  const double from = DegreesFor(from_steps);
  // Every target lies inside the soft limits, also from outside them (after homing the stage
  // stands on a switch beyond them): a move from there must end inside the window, never at
  // another point outside it (issue 17).
  const bool inside = deg >= config_.min_deg && deg <= config_.max_deg;
  const bool retreat = reach == Reach::kRetreat &&
                       ((from < config_.min_deg && deg > from && deg < config_.min_deg) ||
                        (from > config_.max_deg && deg < from && deg > config_.max_deg));
  if (inside || retreat) return {};
  const bool beyond = from < config_.min_deg || from > config_.max_deg;
  return std::unexpected(
      Error{ErrorCode::kInvalidArgument,
            "axis " + config_.name + ": " + Fixed(deg, 3) + " deg outside the soft limits [" +
                Fixed(config_.min_deg, 2) + ", " + Fixed(config_.max_deg, 2) + "]" +
                (beyond ? "; from " + Fixed(from, 3) +
                              " deg (outside them) a move must end inside them (a jog may "
                              "step towards them)"
                        : ""),
            std::string(controller_->port()), 0, -1});
}

Status Axis::MoveToSteps(std::int64_t steps, std::stop_token stop) {
  auto st = controller_->QueryStatus(config_.motor);
  if (!st) {
    homed_ = false;
    return std::unexpected(st.error());
  }
  if (!st->homed) {
    homed_ = false;
    return std::unexpected(Fault("the controller lost its reference (reset or e-stop?)"));
  }
  const double distance = static_cast<double>(steps - st->position_steps);
  if (distance == 0.0) return {};
  if (auto ok = controller_->MoveAbsolute(config_.motor, steps); !ok) return ok;
  return WaitForStandstill(steps, PlannedSeconds(distance), distance > 0.0 ? 1 : -1, stop);
}

Status Axis::WaitForStandstill(std::int64_t target, double planned_s, int direction,
                               std::stop_token stop) {
  const bool homing = direction == 0;
  const double timeout_s = config_.timeout_factor * planned_s + config_.timeout_margin_s;
  const Nanoseconds deadline = clock_->Now() + FromSeconds(timeout_s);
  const Nanoseconds poll = FromSeconds(config_.poll_interval_s);
  for (;;) {
    auto st = controller_->QueryStatus(config_.motor);
    if (!st) {
      homed_ = false;
      return std::unexpected(st.error());
    }
    if (observer_) observer_(StatusFrom(*st));  // the last one stands still
    if (st->fault_code != 0) {
      homed_ = false;
      return std::unexpected(
          Fault("controller fault " + std::to_string(st->fault_code) + ": " + st->fault_text));
    }
    // A switch in the direction of travel is a fault; the one being left behind (e.g. the
    // reference switch right after homing) is not.
    const bool hit = (direction > 0 && st->limit_positive) || (direction < 0 && st->limit_negative);
    if (hit) {
      homed_ = false;
      return std::unexpected(Fault(std::string("limit switch ") + (direction > 0 ? "+" : "-") +
                                   " hit at " + std::to_string(st->position_steps) + " steps"));
    }
    if (!st->moving) {
      if (homing || st->position_steps == target) return {};
      homed_ = false;
      return std::unexpected(Fault("stopped at " + std::to_string(st->position_steps) +
                                   " steps, commanded " + std::to_string(target)));
    }
    if (EmergencyStopLatched()) return KillForEmergencyStop();
    if (stop.stop_requested()) return StopAndSettle();
    if (clock_->Now() > deadline) {
      (void)controller_->Kill();
      homed_ = false;
      return std::unexpected(
          Fault("no standstill within " + Fixed(timeout_s, 1) + " s (stalled?); motors killed"));
    }
    clock_->SleepFor(poll);
  }
}

Status Axis::StopAndSettle() {
  if (auto ok = controller_->Stop(); !ok) {
    homed_ = false;
    return ok;
  }
  // A decelerating stop takes v/a; wait for it (bounded) so the caller gets a standing stage.
  const double v = config_.speed_deg_s * config_.steps_per_degree;
  const double a = config_.accel_deg_s2 * config_.steps_per_degree;
  const Nanoseconds deadline = clock_->Now() + FromSeconds(2.0 * v / a + config_.timeout_margin_s);
  for (;;) {
    auto st = controller_->QueryStatus(config_.motor);
    if (!st) {
      homed_ = false;
      return std::unexpected(st.error());
    }
    if (!st->moving) break;
    if (EmergencyStopLatched()) return KillForEmergencyStop();  // pressed while decelerating
    if (clock_->Now() > deadline) {
      (void)controller_->Kill();
      homed_ = false;
      return std::unexpected(Fault("did not come to rest after a stop; motors killed"));
    }
    clock_->SleepFor(FromSeconds(config_.poll_interval_s));
  }
  return std::unexpected(Error{ErrorCode::kCancelled,
                               "axis " + config_.name + ": stopped on request",
                               std::string(controller_->port()), 0, -1});
}

Status Axis::KillForEmergencyStop() {
  homed_ = false;
  if (auto ok = controller_->Kill(); !ok) return ok;
  estop_->NoteKill(clock_->Now());
  return std::unexpected(
      Error{ErrorCode::kCancelled,
            "axis " + config_.name + ": emergency stop (motors killed; home again)",
            std::string(controller_->port()), 0, -1});
}

Status Axis::RefuseIfEmergencyStopped() const {
  if (!EmergencyStopLatched()) return {};
  return std::unexpected(Error{
      ErrorCode::kCancelled, "axis " + config_.name + ": emergency stop latched; release it first",
      std::string(controller_->port()), 0, -1});
}

AxisStatus Axis::StatusFrom(const MotorStatus& st) const {
  AxisStatus a;
  a.position_steps = st.position_steps;
  a.position_deg = DegreesFor(st.position_steps);
  a.moving = st.moving;
  a.homed = homed() && st.homed;
  a.limit_positive = st.limit_positive;
  a.limit_negative = st.limit_negative;
  return a;
}

Result<AxisStatus> Axis::QueryStatus() {
  auto st = controller_->QueryStatus(config_.motor);
  if (!st) return std::unexpected(st.error());
  return StatusFrom(*st);
}

}  // namespace probecal::traverse
