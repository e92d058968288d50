// Simulated Grbl 1.1: execution of received lines ($ system commands, settings, jogs, G-code)
// and the homing cycle.
#include <cmath>

#include "grbl_device_impl.hpp"

namespace probecal::traverse {

using grbl::MachineState;

namespace {

// Settings Grbl stores as integers (printed without decimals).
bool IntegerSetting(int n) {
  return n <= 6 || n == 10 || n == 13 || (n >= 20 && n <= 23) || n == 26 || (n >= 30 && n <= 32);
}

}  // namespace

void GrblDevice::Impl::ProcessLines() {
  while (!lines.empty() && !critical && !homing && !no_reply) {
    const std::string clean = grbl::CleanLine(lines.front());
    const int result = clean.size() >= grbl::kLineBufferSize ? 11 : ExecuteLine(clean);
    if (result == kBlocked) return;
    lines.pop_front();
    if (result == 0) {
      Emit("ok");
    } else if (result > 0) {
      Emit(grbl::FormatError(result));
    }
  }
}

int GrblDevice::Impl::ExecuteLine(const std::string& line) {
  if (line.empty()) return 0;  // Grbl answers empty lines with ok (used to sync)
  if (line.front() == '$') return SystemCommand(line);
  return GcodeLine(line);
}

int GrblDevice::Impl::SystemCommand(const std::string& line) {
  const bool idle_or_alarm = state == MachineState::kIdle || state == MachineState::kAlarm;
  if (line == "$") {
    Emit("[HLP:$$ $# $G $I $N $x=val $Nx=line $J=line $SLP $C $X $H ~ ! ? ctrl-x]");
    return 0;
  }
  if (line[1] == 'J') {
    if (state != MachineState::kIdle && state != MachineState::kJog) return 8;
    if (line.size() < 3 || line[2] != '=') return 3;
    return Jog(line.substr(3));
  }
  if (line == "$$") {
    if (state == MachineState::kRun || state == MachineState::kHold) return 8;
    for (const auto& [n, v] : settings) Emit(grbl::FormatSetting(n, v, IntegerSetting(n) ? 0 : 3));
    return 0;
  }
  if (line == "$G") {
    Emit(std::string("[GC:G") + std::to_string(motion_mode) + " G54 G17 " +
         (inches ? "G20" : "G21") + (incremental ? " G91" : " G90") + " G94 M5 M9 T0 F" +
         grbl::FormatNumber(feed.value_or(0.0), 0) + " S0]");
    return 0;
  }
  if (line == "$I") {
    Emit("[VER:" + options.version + ".20190825:]");
    Emit("[OPT:V,15,128]");
    return 0;
  }
  if (line == "$X") {
    if (state == MachineState::kAlarm) {
      Emit(grbl::FormatFeedback("MSG", grbl::kMsgUnlocked));
      state = MachineState::kIdle;
    }
    return 0;
  }
  if (!idle_or_alarm) return 8;
  if (line == "$H") {
    if (Set(22) == 0.0) return 5;
    StartHoming();
    return kNoResponse;  // ok when the cycle has finished
  }
  if (line[1] >= '0' && line[1] <= '9') return WriteSetting(line);
  return 3;  // $#, $N, $C, $SLP, $RST, $Hx: not simulated
}

int GrblDevice::Impl::WriteSetting(const std::string& line) {
  std::size_t pos = 1;
  const auto number = grbl::ReadGrblFloat(line, pos);
  if (!number) return 2;
  if (pos >= line.size() || line[pos] != '=') return 3;
  ++pos;
  const auto value = grbl::ReadGrblFloat(line, pos);
  if (!value) return 2;
  if (pos != line.size() || *number > 255.0 || std::floor(*number) != *number) return 3;
  const int n = static_cast<int>(*number);
  if (!settings.contains(n)) return 3;
  if (*value < 0.0) return 4;
  if (n == 0 && *value < 3.0) return 6;
  if (n == 20 && *value != 0.0 && Set(22) == 0.0) return 10;
  settings[n] = IntegerSetting(n) ? std::floor(*value) : *value;
  return 0;
}

// Target in machine mm of a block: G53 machine, G91 incremental to the parser position, G90
// absolute in work coordinates (MPos = WPos + WCO).
namespace {
Axes BlockTarget(const grbl::GcodeBlock& block, const Axes& gc_mm, const Axes& wco,
                 bool incremental, bool inches) {
  Axes target = gc_mm;
  for (std::size_t i = 0; i < grbl::kAxisCount; ++i) {
    if (!block.axes[i]) continue;
    const double v = *block.axes[i] * (inches ? grbl::kMmPerInch : 1.0);
    target[i] = block.machine_coordinates ? v : incremental ? gc_mm[i] + v : v + wco[i];
  }
  return target;
}
}  // namespace

bool GrblDevice::Impl::WithinTravel(const Axes& target_mm) const {
  for (std::size_t i = 0; i < grbl::kAxisCount; ++i) {
    const double travel = Set(130 + static_cast<int>(i));
    const bool home_negative = (static_cast<int>(Set(23)) >> i) & 1;
    const double lo = options.homing_force_set_origin && home_negative ? 0.0 : -travel;
    const double hi = options.homing_force_set_origin && home_negative ? travel : 0.0;
    if (target_mm[i] < lo || target_mm[i] > hi) return false;
  }
  return true;
}

int GrblDevice::Impl::Jog(const std::string& text) {
  const auto block = grbl::ParseGcodeBlock(text, true);
  if (!block) return block.error();
  const bool jog_inches = block->inches.value_or(inches);
  const Axes target = BlockTarget(*block, gc_mm, options.work_offset_mm,
                                  block->incremental.value_or(incremental), jog_inches);
  if (Set(20) != 0.0 && !WithinTravel(target)) return 15;
  if (motion) return kBlocked;  // planner of one: wait for the running jog
  StartMotion(target, *block->feed * (jog_inches ? grbl::kMmPerInch : 1.0), false, true);
  return 0;
}

int GrblDevice::Impl::GcodeLine(const std::string& line) {
  if (state == MachineState::kAlarm || state == MachineState::kJog) return 9;
  const auto block = grbl::ParseGcodeBlock(line, false);
  if (!block) return block.error();
  const bool block_inches = block->inches.value_or(inches);
  const bool block_incremental = block->incremental.value_or(incremental);
  const int mode = block->motion.value_or(motion_mode);
  const auto block_feed =
      block->feed ? std::optional(*block->feed * (block_inches ? grbl::kMmPerInch : 1.0)) : feed;
  const bool moves = block->HasAxisWords();
  if (moves && mode == 1 && !block_feed) return 22;
  const Axes target =
      BlockTarget(*block, gc_mm, options.work_offset_mm, block_incremental, block_inches);
  if (moves && motion) return kBlocked;  // planner of one
  inches = block_inches;
  incremental = block_incremental;
  motion_mode = mode;
  feed = block_feed;
  if (!moves) return 0;
  if (Set(20) != 0.0 && !WithinTravel(target)) {
    HardLimit(2);  // soft limit: ALARM:2, position kept, reset to continue
    return kNoResponse;
  }
  StartMotion(target, feed.value_or(0.0), mode == 0, false);
  return 0;
}

void GrblDevice::Impl::StartHoming() {
  GrblHoming plan;
  plan.end = time;
  const int dir_mask = static_cast<int>(Set(23));
  Nanoseconds fail_at = Nanoseconds::max();
  for (std::size_t i = 0; i < grbl::kAxisCount; ++i) {
    if (!((options.homing_axes_mask >> i) & 1U)) continue;
    const double spm = Spm(i);
    const double dir = ((dir_mask >> i) & 1) ? -1.0 : 1.0;
    const double seek = Set(25) / 60.0 * spm;  // steps/s
    const double locate = Set(24) / 60.0 * spm;
    const double pulloff = Set(27) * spm;
    const double search = 1.5 * Set(130 + static_cast<int>(i)) * spm;
    const GrblSimulatedAxis& axis = options.axes[i];
    const auto sw_mm = dir < 0.0 ? axis.switch_negative_mm : axis.switch_positive_mm;
    const double start = steps[i] + offset[i];
    Nanoseconds t = time;
    auto& segments = plan.segments[i];
    const auto add = [&](double from, double to, double rate) {
      const Nanoseconds end = t + FromSeconds(std::abs(to - from) / rate);
      segments.push_back(GrblHomingSegment{t, end, from, to});
      t = end;
    };
    const double sw = sw_mm ? *sw_mm * spm : 0.0;
    const double distance = (sw - start) * dir;
    if (!sw_mm || distance > search || (distance < 0.0 && !InSwitchZone(i, start))) {
      add(start, start + dir * search, seek);  // Grbl gives up after 1.5 x max travel
      fail_at = std::min(fail_at, t);
      continue;
    }
    const double hit = distance < 0.0 ? start : sw;  // already on the switch: found at once
    add(start, hit, seek);
    add(hit, hit - dir * pulloff, seek);
    add(hit - dir * pulloff, hit, locate);
    add(hit, hit - dir * pulloff, seek);
    plan.end = std::max(plan.end, t);
  }
  if (fail_at != Nanoseconds::max()) {
    plan.end = fail_at;
    plan.fail_alarm = 9;
  }
  homing = plan;
  state = MachineState::kHome;
  substate = -1;
  if (stall_armed) {  // an injected stall freezes the cycle too
    stalled = true;
    stall_steps = steps;
  }
}

void GrblDevice::Impl::FinishHoming() {
  const Axes stage = StageSteps(homing->end);
  if (homing->fail_alarm != 0) {
    for (std::size_t i = 0; i < grbl::kAxisCount; ++i) steps[i] = std::round(stage[i] - offset[i]);
    last_alarm = homing->fail_alarm;
    homing.reset();
    state = MachineState::kAlarm;
    Emit(grbl::FormatAlarm(last_alarm));
    Reinitialize();  // Grbl resets after a homing failure: welcome and alarm lock again
    return;
  }
  const int dir_mask = static_cast<int>(Set(23));
  for (std::size_t i = 0; i < grbl::kAxisCount; ++i) {
    if (!((options.homing_axes_mask >> i) & 1U)) continue;
    const double spm = Spm(i);
    double origin_mm = 0.0;
    if (!options.homing_force_set_origin) {  // Grbl's default machine space is [-travel, 0]
      const bool negative = (dir_mask >> i) & 1;
      origin_mm = negative ? -Set(130 + static_cast<int>(i)) + Set(27) : -Set(27);
    }
    steps[i] = static_cast<double>(std::llround(origin_mm * spm));
    offset[i] = std::round(stage[i]) - steps[i];
  }
  homing.reset();
  state = MachineState::kIdle;
  substate = -1;
  SyncParser();
  Emit("ok");
}

}  // namespace probecal::traverse
