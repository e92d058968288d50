// Simulated Grbl 1.1: the SimulatedDevice interface, status reports, published positions, fault
// injection and inspection.
#include <cmath>

#include "grbl_device_impl.hpp"

namespace probecal::traverse {

using grbl::MachineState;

namespace {
bool IsRealTime(std::uint8_t b) {
  return b == grbl::kStatusQuery || b == grbl::kCycleStart || b == grbl::kFeedHold ||
         b == grbl::kSoftReset || b >= 0x80;
}
}  // namespace

void GrblDevice::Receive(std::span<const std::uint8_t> bytes, Nanoseconds now) {
  Impl& d = *impl_;
  d.AdvanceTo(now);
  if (d.no_reply || d.disconnect) return;  // hung firmware / link gone: input lost
  if (d.boot_pending) {                    // the board resets as the port opens
    d.boot_pending = false;
    d.Boot();
    d.Publish();
    return;
  }
  for (const std::uint8_t b : bytes) {
    if (IsRealTime(b)) {
      d.RealTime(b);
    } else if (b == '\n' || b == '\r') {
      d.lines.push_back(std::move(d.partial));
      d.partial.clear();
      d.ProcessLines();
    } else {
      std::size_t pending = d.partial.size();
      for (const std::string& l : d.lines) pending += l.size() + 1;
      if (pending < grbl::kRxBufferSize) d.partial += static_cast<char>(b);  // else: overrun
    }
  }
  d.ProcessLines();
  d.Publish();
}

void GrblDevice::Poll(Nanoseconds now, std::vector<std::uint8_t>& out) {
  Impl& d = *impl_;
  d.AdvanceTo(now);
  d.Publish();
  out.insert(out.end(), d.out.begin(), d.out.end());
  d.out.clear();
}

std::optional<Nanoseconds> GrblDevice::NextEventTime() const {
  if (!impl_->out.empty()) return impl_->time;
  const auto [at, event] = impl_->NextEvent();
  if (event == GrblEvent::kNone) return std::nullopt;
  return at;
}

bool GrblDevice::WantsDisconnect() const { return impl_->disconnect; }

void GrblDevice::Disconnected(Nanoseconds now) {
  impl_->AdvanceTo(now);
  impl_->out.clear();
  if (impl_->options.reset_on_connect) impl_->boot_pending = true;
}

void GrblDevice::InjectFault(GrblFault fault, Nanoseconds now) {
  Impl& d = *impl_;
  d.AdvanceTo(now);
  switch (fault) {
    case GrblFault::kNoReply:
      d.no_reply = true;
      break;
    case GrblFault::kGarbage:
      d.garbage = true;
      break;
    case GrblFault::kDisconnect:
      d.disconnect = true;
      break;
    case GrblFault::kLimitTrip: {
      if (d.critical) break;
      std::size_t axis = 0;
      if (d.motion) {
        double longest = 0.0;
        for (std::size_t i = 0; i < grbl::kAxisCount; ++i) {
          const double len = std::abs(d.motion->to[i] - d.motion->from[i]);
          if (len > longest) longest = len, axis = i;
        }
        d.StopMotionAt(d.stalled ? 0.0 : d.PathS(d.time), true);
        if (d.stalled) d.steps = d.stall_steps, d.SyncParser();
      } else if (d.homing) {
        const Axes m = d.MachineSteps(d.time);
        for (std::size_t i = 0; i < grbl::kAxisCount; ++i) d.steps[i] = std::round(m[i]);
        d.homing.reset();
        d.SyncParser();
      }
      d.stalled = false;
      d.forced_pin[axis] = true;
      d.HardLimit(1);
      break;
    }
    case GrblFault::kStall:
      d.stall_armed = true;
      if (d.motion || d.homing) {
        d.stall_steps = d.MachineSteps(d.time);
        d.stalled = true;
      }
      break;
    case GrblFault::kEStop:
      d.SoftReset(true);
      break;
  }
  d.Publish();
}

void GrblDevice::ClearFaults() {
  Impl& d = *impl_;
  d.no_reply = false;
  d.garbage = false;
  d.disconnect = false;
  d.stall_armed = false;
}

GrblDeviceSnapshot GrblDevice::Snapshot(Nanoseconds now) {
  Impl& d = *impl_;
  d.AdvanceTo(now);
  GrblDeviceSnapshot s;
  s.state = d.state;
  s.substate = d.substate;
  s.waiting_for_reset = d.critical;
  s.machine_steps = d.MachineSteps(d.time);
  s.stage_steps = d.StageSteps(d.time);
  s.last_alarm = d.last_alarm;
  s.resets = d.resets;
  return s;
}

double GrblDevice::Setting(int number) const { return impl_->Set(number); }

void GrblDevice::Impl::StatusReport() {
  grbl::StatusReport r;
  r.state = state;
  r.substate = substate;
  const bool report_inches = Set(13) != 0.0;
  const double scale = report_inches ? 1.0 / grbl::kMmPerInch : 1.0;
  const int mask = static_cast<int>(Set(10));
  const Axes m = MachineSteps(time);
  const Axes stage = StageSteps(time);
  r.machine_position = (mask & 1) != 0;
  const bool moving = motion.has_value() || homing.has_value();
  for (std::size_t i = 0; i < grbl::kAxisCount; ++i) {
    double mm = m[i] / Spm(i);
    if (!r.machine_position) mm -= options.work_offset_mm[i];
    r.position.push_back(mm * scale);
    if (InSwitchZone(i, stage[i]) || forced_pin[i]) r.pins += grbl::kAxisLetters[i];
  }
  if (mask & 2) {
    std::size_t pending = partial.size();
    for (const std::string& l : lines) pending += l.size() + 1;
    r.buffer = std::pair{motion ? 14 : 15, static_cast<int>(grbl::kRxBufferSize - pending)};
  }
  const double v = !motion ? 0.0 : stalled ? motion->feed_mm_min : PathV(time) * 60.0;
  r.feed = v * scale;
  r.spindle = 0.0;
  if (wco_countdown <= 0) {
    std::vector<double> wco;
    for (double w : options.work_offset_mm) wco.push_back(w * scale);
    r.work_offset = wco;
    wco_countdown = (moving ? 30 : 10) - 1;
  } else {
    --wco_countdown;
  }
  if (ov_countdown <= 0 && !r.work_offset) {
    r.overrides = std::array<int, 3>{100, 100, 100};
    ov_countdown = (moving ? 20 : 10) - 1;
  } else if (ov_countdown > 0) {
    --ov_countdown;
  }
  Emit(grbl::FormatStatusReport(r,
                                report_inches ? grbl::kCoordDecimalsInch : grbl::kCoordDecimalsMm));
}

void GrblDevice::Impl::Publish() {
  if (!options.positions) return;
  const Axes stage = StageSteps(time);
  for (std::size_t i = 0; i < grbl::kAxisCount; ++i) {
    options.positions->Set(static_cast<int>(i) + 1, stage[i]);
  }
}

}  // namespace probecal::traverse
