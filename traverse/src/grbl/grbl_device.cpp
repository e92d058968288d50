// Simulated Grbl 1.1: clock-driven state, motion, real-time bytes and resets.
// Line execution is in grbl_device_lines.cpp.
#include <cmath>
#include <limits>

#include "grbl_device_impl.hpp"

namespace probecal::traverse {

using grbl::MachineState;

namespace {
constexpr std::array<std::uint8_t, 9> kGarbage = {0xF8, 0x1B, '~',  0x92, 'g',
                                                  0x00, 0xC3, '\r', '\n'};
double Sign(double x) { return x > 0.0 ? 1.0 : x < 0.0 ? -1.0 : 0.0; }
}  // namespace

std::map<int, double> GrblDevice::DefaultSettings() {
  return {{0, 10},   {1, 25},     {2, 0},      {3, 0},     {4, 0},      {5, 0},      {6, 0},
          {10, 1},   {11, 0.010}, {12, 0.002}, {13, 0},    {20, 0},     {21, 1},     {22, 1},
          {23, 7},   {24, 25.0},  {25, 500.0}, {26, 250},  {27, 1.0},   {30, 1000},  {31, 0},
          {32, 0},   {100, 100},  {101, 100},  {102, 100}, {110, 1200}, {111, 1200}, {112, 1200},
          {120, 50}, {121, 50},   {122, 50},   {130, 200}, {131, 200},  {132, 200}};
}

GrblDevice::Impl::Impl(GrblDeviceOptions o) : options(std::move(o)) {
  settings = DefaultSettings();
  for (const auto& [n, v] : options.settings) settings[n] = v;
  for (std::size_t i = 0; i < grbl::kAxisCount; ++i) {
    steps[i] = std::round(options.axes[i].initial_position_mm * Spm(i));  // stage at power-up
  }
  Boot();
  if (options.reset_on_connect) {
    out.clear();  // the welcome of this power-up goes nowhere; the connection reboots the board
    boot_pending = true;
  }
}

GrblDevice::GrblDevice(GrblDeviceOptions options)
    : impl_(std::make_unique<Impl>(std::move(options))) {}
GrblDevice::~GrblDevice() = default;

double GrblDevice::Impl::Set(int n) const {
  const auto it = settings.find(n);
  return it == settings.end() ? 0.0 : it->second;
}

void GrblDevice::Impl::Emit(const std::string& line) {
  if (no_reply || disconnect) return;
  if (garbage) {
    out.insert(out.end(), kGarbage.begin(), kGarbage.end());
    return;
  }
  out.insert(out.end(), line.begin(), line.end());
  out.push_back('\r');
  out.push_back('\n');
}

void GrblDevice::Impl::Boot() {
  // Power-up: Grbl's step count starts at 0 wherever the stage stands.
  const Axes stage = StageSteps(time);
  motion.reset();
  homing.reset();
  stalled = false;
  for (std::size_t i = 0; i < grbl::kAxisCount; ++i) {
    offset[i] = std::round(stage[i]);
    steps[i] = 0.0;
  }
  state = Set(22) != 0.0 ? MachineState::kAlarm : MachineState::kIdle;
  Reinitialize();
}

void GrblDevice::Impl::Reinitialize() {
  lines.clear();
  partial.clear();
  critical = false;
  forced_pin = {};
  motion.reset();
  homing.reset();
  stalled = false;
  if (state != MachineState::kAlarm) state = MachineState::kIdle;
  substate = -1;
  incremental = false;
  inches = false;
  motion_mode = 0;
  feed.reset();
  SyncParser();
  wco_countdown = 0;
  ov_countdown = 1;
  Emit(grbl::FormatWelcome(options.version));
  if (state == MachineState::kAlarm) {
    Emit(grbl::FormatFeedback("MSG", grbl::kMsgAlarmLock));
  }
}

void GrblDevice::Impl::SyncParser() {
  for (std::size_t i = 0; i < grbl::kAxisCount; ++i) gc_mm[i] = steps[i] / Spm(i);
}

double GrblDevice::Impl::PathS(Nanoseconds t) const {
  if (motion->holding) return motion->hold_s0 + motion->hold.S(ToSeconds(t - motion->hold_start));
  return motion->leg_s0 + motion->leg.S(ToSeconds(t - motion->leg_start));
}

double GrblDevice::Impl::PathV(Nanoseconds t) const {
  if (motion->holding) return motion->hold.V(ToSeconds(t - motion->hold_start));
  return motion->leg.V(ToSeconds(t - motion->leg_start));
}

Axes GrblDevice::Impl::MachineSteps(Nanoseconds t) const {
  if (stalled && (motion || homing)) return stall_steps;
  if (homing) {
    Axes stage = StageSteps(t);
    for (std::size_t i = 0; i < grbl::kAxisCount; ++i) stage[i] -= offset[i];
    return stage;
  }
  if (!motion) return steps;
  const double f = motion->length_mm > 0.0 ? PathS(t) / motion->length_mm : 1.0;
  Axes m{};
  for (std::size_t i = 0; i < grbl::kAxisCount; ++i) {
    m[i] = motion->from[i] + (motion->to[i] - motion->from[i]) * f;
  }
  return m;
}

Axes GrblDevice::Impl::StageSteps(Nanoseconds t) const {
  Axes stage{};
  if (homing && !stalled) {
    for (std::size_t i = 0; i < grbl::kAxisCount; ++i) {
      const auto& segments = homing->segments[i];
      stage[i] = steps[i] + offset[i];
      for (const GrblHomingSegment& s : segments) {
        if (t >= s.end) {
          stage[i] = s.to;
        } else if (t > s.start) {
          stage[i] = s.from + (s.to - s.from) * ToSeconds(t - s.start) / ToSeconds(s.end - s.start);
          break;
        } else {
          break;
        }
      }
    }
    return stage;
  }
  const Axes m = MachineSteps(t);
  for (std::size_t i = 0; i < grbl::kAxisCount; ++i) stage[i] = m[i] + offset[i];
  return stage;
}

bool GrblDevice::Impl::InSwitchZone(std::size_t axis, double stage_steps) const {
  const GrblSimulatedAxis& a = options.axes[axis];
  const double spm = Spm(axis);
  return (a.switch_negative_mm && stage_steps <= *a.switch_negative_mm * spm) ||
         (a.switch_positive_mm && stage_steps >= *a.switch_positive_mm * spm);
}

void GrblDevice::Impl::StartMotion(const Axes& target_mm, double feed_mm_min, bool rapid,
                                   bool jog) {
  gc_mm = target_mm;
  GrblMotion m;
  m.jog = jog;
  m.from = steps;
  double length2 = 0.0;
  Axes delta_mm{};
  for (std::size_t i = 0; i < grbl::kAxisCount; ++i) {
    m.to[i] = static_cast<double>(grbl::GrblStepsOf(target_mm[i], Spm(i)));
    delta_mm[i] = (m.to[i] - m.from[i]) / Spm(i);
    length2 += delta_mm[i] * delta_mm[i];
  }
  m.length_mm = std::sqrt(length2);
  if (m.length_mm == 0.0) return;
  m.v_max = rapid ? std::numeric_limits<double>::infinity() : feed_mm_min / 60.0;
  m.accel = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < grbl::kAxisCount; ++i) {
    if (delta_mm[i] == 0.0) continue;
    const double u = std::abs(delta_mm[i]) / m.length_mm;
    m.v_max = std::min(m.v_max, Set(110 + static_cast<int>(i)) / 60.0 / u);
    m.accel = std::min(m.accel, Set(120 + static_cast<int>(i)) / u);
  }
  m.feed_mm_min = m.v_max * 60.0;
  m.leg = grbl::Trapezoid::Make(m.length_mm, m.v_max, m.accel);
  m.leg_start = time;
  if (Set(21) != 0.0) {  // hard limits: where the path enters a switch zone
    for (std::size_t i = 0; i < grbl::kAxisCount; ++i) {
      const double a = m.from[i] + offset[i];
      const double b = m.to[i] + offset[i];
      if (a == b || InSwitchZone(i, a)) continue;
      const GrblSimulatedAxis& ax = options.axes[i];
      const auto sw = b < a ? ax.switch_negative_mm : ax.switch_positive_mm;
      if (!sw) continue;
      const double s = *sw * Spm(i);
      if ((b < a && b <= s) || (b > a && b >= s)) {
        const double at = (s - a) / (b - a) * m.length_mm;
        m.switch_s = m.switch_s ? std::min(*m.switch_s, at) : at;
      }
    }
  }
  motion = m;
  state = jog ? MachineState::kJog : MachineState::kRun;
  substate = -1;
  if (stall_armed) {
    stalled = true;
    stall_steps = steps;
  }
}

void GrblDevice::Impl::StopMotionAt(double s, bool abrupt) {
  const double f = motion->length_mm > 0.0 ? s / motion->length_mm : 1.0;
  for (std::size_t i = 0; i < grbl::kAxisCount; ++i) {
    const double d = motion->to[i] - motion->from[i];
    steps[i] = std::round(motion->from[i] + d * f);
    if (abrupt) offset[i] += Sign(d) * options.abort_slip_steps;  // the stage overruns
  }
  motion.reset();
  SyncParser();
}

std::pair<Nanoseconds, GrblEvent> GrblDevice::Impl::NextEvent() const {
  if (stalled) return {Nanoseconds::max(), GrblEvent::kNone};
  if (homing) return {homing->end, GrblEvent::kHomingEnd};
  if (!motion) return {Nanoseconds::max(), GrblEvent::kNone};
  const GrblMotion& m = *motion;
  Nanoseconds end{};
  double s0 = 0.0, distance = 0.0, t_switch = 0.0;
  Nanoseconds start{};
  if (m.holding) {
    if (state == MachineState::kHold && substate == 0)
      return {Nanoseconds::max(), GrblEvent::kNone};
    start = m.hold_start;
    end = start + FromSeconds(m.hold.Duration());
    s0 = m.hold_s0;
    distance = m.hold.Distance();
    if (m.switch_s) t_switch = m.hold.TimeAt(*m.switch_s - s0);
  } else {
    start = m.leg_start;
    end = start + FromSeconds(m.leg.Duration());
    s0 = m.leg_s0;
    distance = m.leg.length;
    if (m.switch_s) t_switch = m.leg.TimeAt(*m.switch_s - s0);
  }
  if (m.switch_s && *m.switch_s >= s0 && *m.switch_s <= s0 + distance) {
    const Nanoseconds at = start + FromSeconds(t_switch);
    if (at <= end) return {at, GrblEvent::kSwitch};
  }
  return {end, m.holding ? GrblEvent::kHoldEnd : GrblEvent::kLegEnd};
}

void GrblDevice::Impl::Fire(GrblEvent event) {
  switch (event) {
    case GrblEvent::kLegEnd:
      steps = motion->to;
      motion.reset();
      state = MachineState::kIdle;
      substate = -1;
      break;
    case GrblEvent::kHoldEnd:
      if (motion->jog) {  // a hold cancels a jog: flush, back to Idle
        StopMotionAt(motion->hold_s0 + motion->hold.Distance(), false);
        state = MachineState::kIdle;
        substate = -1;
      } else {
        substate = 0;  // Hold:0, ready to resume
      }
      break;
    case GrblEvent::kSwitch:
      StopMotionAt(*motion->switch_s, true);
      HardLimit(1);
      break;
    case GrblEvent::kHomingEnd:
      FinishHoming();
      break;
    case GrblEvent::kNone:
      break;
  }
}

void GrblDevice::Impl::AdvanceTo(Nanoseconds now) {
  for (int guard = 0; guard < 100000; ++guard) {
    ProcessLines();
    const auto [at, event] = NextEvent();
    if (event == GrblEvent::kNone || at > now) break;
    time = std::max(time, at);
    Fire(event);
  }
  time = std::max(time, now);
}

void GrblDevice::Impl::HardLimit(int alarm) {
  state = MachineState::kAlarm;
  substate = -1;
  critical = true;
  last_alarm = alarm;
  Emit(grbl::FormatAlarm(alarm));
  Emit(grbl::FormatFeedback("MSG", grbl::kMsgResetToContinue));
}

void GrblDevice::Impl::BeginHold() {
  GrblMotion& m = *motion;
  m.hold_s0 = PathS(time);
  m.hold = grbl::Deceleration{PathV(time), m.accel};
  m.hold_start = time;
  m.holding = true;
  if (!m.jog) {
    state = MachineState::kHold;
    substate = 1;
  }
}

void GrblDevice::Impl::RealTime(std::uint8_t byte) {
  const bool in_motion = motion && !motion->holding && !stalled;
  switch (byte) {
    case grbl::kStatusQuery:
      if (!critical && !homing) StatusReport();
      break;
    case grbl::kFeedHold:
      if (critical || homing || state == MachineState::kAlarm) break;
      if (in_motion) {
        BeginHold();
      } else if (!motion && state == MachineState::kIdle) {
        state = MachineState::kHold;  // Grbl: hold in Idle completes at once
        substate = 0;
      }
      break;
    case grbl::kCycleStart:
      if (state == MachineState::kHold && substate == 0) {
        if (motion) {
          GrblMotion& m = *motion;
          m.leg_s0 = m.hold_s0 + m.hold.Distance();
          m.leg = grbl::Trapezoid::Make(m.length_mm - m.leg_s0, m.v_max, m.accel);
          m.leg_start = time;
          m.holding = false;
          state = MachineState::kRun;
        } else {
          state = MachineState::kIdle;
        }
        substate = -1;
      }
      break;
    case grbl::kSoftReset:
      SoftReset(false);
      break;
    case grbl::kJogCancel:
      if (state == MachineState::kJog && in_motion) BeginHold();
      break;
    default:
      break;  // overrides, safety door: not simulated
  }
}

void GrblDevice::Impl::SoftReset(bool estop) {
  const bool hold_complete = state == MachineState::kHold && substate == 0;
  const bool moving = homing.has_value() || (motion.has_value() && !hold_complete);
  const int alarm = homing ? 6 : (moving || estop) ? 3 : 0;
  if (homing) {
    const Axes m = MachineSteps(time);
    for (std::size_t i = 0; i < grbl::kAxisCount; ++i) steps[i] = std::round(m[i]);
  } else if (motion) {
    const Axes m = MachineSteps(time);
    for (std::size_t i = 0; i < grbl::kAxisCount; ++i) {
      const double d = motion->to[i] - motion->from[i];
      steps[i] = std::round(m[i]);
      if (moving) offset[i] += Sign(d) * options.abort_slip_steps;
    }
  }
  ++resets;
  if (alarm != 0) {
    last_alarm = alarm;
    Emit(grbl::FormatAlarm(alarm));
    state = MachineState::kAlarm;
  }
  Reinitialize();
}

}  // namespace probecal::traverse
