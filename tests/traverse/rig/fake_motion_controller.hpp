// An in-memory MotionController for the axis and traverse tests: moves take their trapezoid time
// on the injected clock; faults can be injected. (The real drivers are tested against their
// simulators over a pty in tests/traverse/vxm and tests/traverse/grbl.)
#pragma once

#include <cmath>
#include <map>
#include <memory>
#include <string>

#include "probecal/core/clock.hpp"
#include "probecal/traverse/motion_controller.hpp"

namespace probecal::traverse::testing {

class FakeMotionController final : public MotionController {
 public:
  explicit FakeMotionController(std::shared_ptr<Clock> clock) : clock_(std::move(clock)) {}

  struct Motor {
    MotorSettings settings;
    double start = 0.0, target = 0.0;
    Nanoseconds t0{0}, t1{0};
    bool homed = false;
    bool stalled = false;
    double limit_at = NAN;  // a switch that trips when the position passes it
    bool limit_hit = false;
    double home_switch = -1000.0;
  };

  Status Connect() override { return Check(); }
  Status Configure(const MotorSettings& s) override {
    motors_[s.motor].settings = s;
    return Check();
  }
  Status Home(int m) override {
    if (auto ok = Check(); !ok) return ok;
    Motor& mo = motors_[m];
    const double p = Position(mo);
    Start(mo, p, mo.home_switch);
    mo.homed = true;  // the reference is found at the end of the run
    home_pending_ = m;
    return {};
  }
  Status MoveAbsolute(int m, std::int64_t steps) override {
    if (auto ok = Check(); !ok) return ok;
    Motor& mo = motors_[m];
    if (!mo.homed) return MakeError(ErrorCode::kInvalidArgument, "unhomed");
    Start(mo, Position(mo), static_cast<double>(steps));
    ++moves;
    return {};
  }
  Status MoveRelative(int m, std::int64_t steps) override {
    Motor& mo = motors_[m];
    return MoveAbsolute(m, static_cast<std::int64_t>(std::llround(Position(mo))) + steps);
  }
  Status Stop() override {
    ++stops;
    for (auto& [m, mo] : motors_) {
      const double p = Position(mo);
      mo.start = mo.target = std::round(p);
      mo.t0 = mo.t1 = clock_->Now();
    }
    return Check();
  }
  Status Kill() override {
    ++kills;
    for (auto& [m, mo] : motors_) {
      mo.start = mo.target = std::round(Position(mo));
      mo.t0 = mo.t1 = clock_->Now();
      mo.homed = false;
    }
    return {};
  }
  Result<MotorStatus> QueryStatus(int m) override {
    if (auto ok = Check(); !ok) return std::unexpected(ok.error());
    Motor& mo = motors_[m];
    MotorStatus s;
    const double p = Position(mo);
    s.position_steps = std::llround(p);
    s.moving = mo.stalled || clock_->Now() < mo.t1;
    s.homed = mo.homed;
    if (!std::isnan(mo.limit_at) &&
        ((mo.target - mo.limit_at) * (mo.start - mo.limit_at) < 0 || mo.limit_hit)) {
      s.limit_positive = mo.target > mo.limit_at;
      s.limit_negative = !s.limit_positive;
      s.moving = false;
      mo.homed = false;
      mo.limit_hit = true;
    }
    if (home_pending_ == m && !s.moving) {
      // Homing ends at the switch: that position is zero.
      mo.start = mo.target = 0.0;
      home_pending_ = 0;
      s.position_steps = 0;
    }
    return s;
  }
  [[nodiscard]] std::string_view port() const override { return "fake:traverse"; }
  [[nodiscard]] std::string_view model() const override { return "fake"; }

  std::map<int, Motor> motors_;
  bool lose_replies = false;
  int moves = 0, stops = 0, kills = 0;

 private:
  Status Check() const {
    if (!lose_replies) return {};
    return std::unexpected(Error{ErrorCode::kIo, "no reply within 200 ms", "fake:traverse", 0, -1});
  }
  double Position(const Motor& mo) const {
    if (mo.stalled) return mo.start;
    const Nanoseconds now = clock_->Now();
    if (now >= mo.t1 || mo.t1 == mo.t0) return mo.target;
    const double f = ToSeconds(now - mo.t0) / ToSeconds(mo.t1 - mo.t0);
    return mo.start + f * (mo.target - mo.start);
  }
  void Start(Motor& mo, double from, double to) {
    mo.start = from;
    mo.target = to;
    mo.t0 = clock_->Now();
    const double d = std::abs(to - from);
    const double v = mo.settings.speed_steps_s, a = mo.settings.accel_steps_s2;
    const double t = d >= v * v / a ? d / v + v / a : 2.0 * std::sqrt(d / a);
    mo.t1 = mo.t0 + FromSeconds(t);
  }

  std::shared_ptr<Clock> clock_;
  int home_pending_ = 0;
};

}  // namespace probecal::traverse::testing
