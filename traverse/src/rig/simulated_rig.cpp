#include "probecal/traverse/simulated_rig.hpp"

#include <cmath>

#include "probecal/traverse/dsa3217_codec.hpp"
#include "probecal/traverse/dsa3217_device.hpp"
#include "probecal/traverse/grbl_codec.hpp"
#include "probecal/traverse/grbl_device.hpp"
#include "probecal/traverse/streamer_device.hpp"
#include "probecal/traverse/vxm_device.hpp"

namespace probecal::traverse {
namespace {

constexpr double kStepsPerDegree = 10.0 / 0.36;  // Vexta 0.36 deg motor, 10:1 gear

// GRBL counts in mm: one "mm" of the simulated rotary stage is 100 steps.
constexpr double kGrblStepsPerUnit = 100.0;
constexpr double kGrblPullOffUnits = 0.5;

void Apply(SimulatedDevice& d, RigFault fault, int motor, Nanoseconds now) {
  if (auto* vxm = dynamic_cast<VxmDevice*>(&d)) {
    switch (fault) {
      case RigFault::kNoReply:
        vxm->SetNoReply(true);
        break;
      case RigFault::kGarbage:
        vxm->InjectGarbage();
        break;
      case RigFault::kDisconnect:
        vxm->InjectDisconnect();
        break;
      case RigFault::kLimitTrip:
        vxm->TripLimit(motor, true);
        break;
      case RigFault::kStall:
        vxm->Stall(motor);
        break;
      case RigFault::kEStop:
        vxm->EmergencyStop();
        break;
    }
  } else if (auto* g = dynamic_cast<GrblDevice*>(&d)) {
    static constexpr GrblFault kMap[] = {GrblFault::kNoReply,    GrblFault::kGarbage,
                                         GrblFault::kDisconnect, GrblFault::kLimitTrip,
                                         GrblFault::kStall,      GrblFault::kEStop};
    g->InjectFault(kMap[static_cast<int>(fault)], now);
  }
}

}  // namespace

// Forwards to the simulated controller and fires a scheduled fault at its clock time, so a test
// can put a fault exactly in the middle of a move.
class SimulatedRig::FaultScheduler final : public SimulatedDevice {
 public:
  explicit FaultScheduler(std::shared_ptr<SimulatedDevice> inner) : inner_(std::move(inner)) {}
  void Receive(std::span<const std::uint8_t> bytes, Nanoseconds now) override {
    Fire(now);
    inner_->Receive(bytes, now);
  }
  void Poll(Nanoseconds now, std::vector<std::uint8_t>& out) override {
    Fire(now);
    inner_->Poll(now, out);
  }
  [[nodiscard]] std::optional<Nanoseconds> NextEventTime() const override {
    auto t = inner_->NextEventTime();
    if (pending_ && (!t || pending_->at < *t)) return pending_->at;
    return t;
  }
  [[nodiscard]] bool WantsDisconnect() const override { return inner_->WantsDisconnect(); }
  void Disconnected(Nanoseconds now) override { inner_->Disconnected(now); }

  void Schedule(RigFault fault, int motor, Nanoseconds at) { pending_ = Pending{fault, motor, at}; }
  SimulatedDevice& inner() { return *inner_; }

 private:
  struct Pending {
    RigFault fault;
    int motor;
    Nanoseconds at;
  };
  void Fire(Nanoseconds now) {
    if (!pending_ || now < pending_->at) return;
    const Pending p = *pending_;
    pending_.reset();
    Apply(*inner_, p.fault, p.motor, now);
  }
  std::shared_ptr<SimulatedDevice> inner_;
  std::optional<Pending> pending_;
};

std::string_view ToString(RigFault fault) {
  switch (fault) {
    case RigFault::kNoReply:
      return "no reply";
    case RigFault::kGarbage:
      return "garbage";
    case RigFault::kDisconnect:
      return "disconnect";
    case RigFault::kLimitTrip:
      return "limit trip";
    case RigFault::kStall:
      return "stall";
    case RigFault::kEStop:
      return "e-stop";
  }
  return "fault";
}

RigConfig DefaultSimulatedRigConfig(ControllerKind controller, ScannerKind scanner) {
  RigConfig c;
  c.name = "simulated rig";
  c.traverse.controller = controller;
  c.traverse.serial.baud = controller == ControllerKind::kGrbl ? 115200 : 9600;
  c.traverse.reply_timeout_ms = 500;
  AxisConfig pitch;
  pitch.name = "pitch";
  pitch.motor = 1;
  pitch.steps_per_degree = kStepsPerDegree;
  pitch.min_deg = -16.0;
  pitch.max_deg = 16.0;
  pitch.home_deg = -20.0;
  pitch.speed_deg_s = 6.0;
  pitch.accel_deg_s2 = 30.0;
  pitch.backlash_deg = 0.5;
  pitch.home_travel_deg = 80.0;
  AxisConfig yaw = pitch;
  yaw.name = "yaw";
  yaw.motor = 2;
  yaw.min_deg = -19.0;
  yaw.max_deg = 19.0;
  yaw.home_deg = -23.0;
  c.traverse.axes.pitch = pitch;
  c.traverse.axes.yaw = yaw;
  c.scanner.driver = scanner;
  c.scanner.serial.baud = 115200;
  c.scanner.rate_hz = 100.0;
  c.scanner.block_frames = 50;
  for (int r = 0; r < 5; ++r) c.scanner.channels.channel[r] = r;
  c.scanner.channels.channel[static_cast<int>(ChannelRole::kTotal)] = 5;
  return c;
}

Result<std::unique_ptr<SimulatedRig>> SimulatedRig::Start(SimulatedRigOptions options,
                                                          std::shared_ptr<Clock> clock) {
  std::unique_ptr<SimulatedRig> rig(new SimulatedRig());
  rig->config_ = options.rig;
  rig->clock_ = clock;
  rig->positions_ = std::make_shared<MotorPositions>();
  const TraverseConfig& axes = options.rig.traverse.axes;
  if (auto ok = axes.Validate(); !ok) return std::unexpected(ok.error());

  // The tunnel: stage angle = home_deg + (steps from the home switch) / steps_per_degree.
  StageMotors stage;
  stage.pitch_motor = axes.pitch.motor;
  stage.yaw_motor = axes.yaw.motor;
  stage.pitch_steps_per_degree = axes.pitch.steps_per_degree;
  stage.yaw_steps_per_degree = axes.yaw.steps_per_degree;
  stage.pitch_home_deg = axes.pitch.home_deg;
  stage.yaw_home_deg = axes.yaw.home_deg;
  std::vector<SimulatedChannel> channels;
  const ChannelMap& map = options.rig.scanner.channels;
  for (int r = 0; r < kChannelRoleCount; ++r) {
    if (!map.channel[r]) continue;
    // Deterministic zero offsets in +-zero_offset_pa, different per channel.
    const double offset = options.zero_offset_pa * std::sin(1.7 * (r + 1));
    channels.push_back({static_cast<ChannelRole>(r), *map.channel[r], map.conversion[r],
                        r == static_cast<int>(ChannelRole::kSupply) ? 0.0 : offset});
  }
  std::shared_ptr<const ProbeModel> probe = options.probe;
  if (!probe) probe = std::make_shared<HemisphereProbe>();
  const int scanner_channels = options.rig.scanner.driver == ScannerKind::kDsa3217
                                   ? dsa3217::kChannels
                                   : std::max(8, map.ScanChannels().back() + 1);
  rig->tunnel_ = std::make_shared<ProbeInTunnel>(probe, rig->positions_, axes.kinematics, stage,
                                                 options.tunnel, channels, scanner_channels);

  // The controller: switches just beyond the travel, the stage somewhere unhomed.
  auto limits = [](const AxisConfig& a) {
    return std::pair{0.0, (a.max_deg + 3.0 - a.home_deg) * a.steps_per_degree};
  };
  std::shared_ptr<SimulatedDevice> controller;
  if (options.rig.traverse.controller == ControllerKind::kVxm) {
    VxmDeviceOptions o;
    o.motors = std::max(axes.pitch.motor, axes.yaw.motor);
    for (const AxisConfig* a : {&axes.pitch, &axes.yaw}) {
      const auto [lo, hi] = limits(*a);
      o.limit_negative_steps[a->motor - 1] = lo;
      o.limit_positive_steps[a->motor - 1] = hi;
    }
    o.positions = rig->positions_;
    controller = std::make_shared<VxmDevice>(o);
  } else {
    GrblDeviceOptions o;
    for (int k = 0; k < 3; ++k) o.settings[100 + k] = kGrblStepsPerUnit;
    // Homing pulls off the switch by $27; the switch sits that far below the stage's zero so the
    // homed origin is true position 0 (the home_deg reading), as with the VXM.
    o.settings[27] = kGrblPullOffUnits;
    o.settings[24] = 100.0;  // locate feed, mm/min (Grbl's default 25 makes homing take long)
    for (const AxisConfig* a : {&axes.pitch, &axes.yaw}) {
      const auto [lo, hi] = limits(*a);
      GrblSimulatedAxis& g = o.axes[a->motor - 1];
      g.switch_negative_mm = lo / kGrblStepsPerUnit - kGrblPullOffUnits;
      g.switch_positive_mm = hi / kGrblStepsPerUnit;
      g.initial_position_mm = 0.4 * hi / kGrblStepsPerUnit;
      o.settings[110 + a->motor - 1] =
          60.0 * a->speed_deg_s * a->steps_per_degree / kGrblStepsPerUnit * 2.0;
      o.settings[130 + a->motor - 1] = (hi + a->steps_per_degree) / kGrblStepsPerUnit;
    }
    o.positions = rig->positions_;
    controller = std::make_shared<GrblDevice>(o);
  }
  rig->faults_ = std::make_shared<FaultScheduler>(controller);
  auto controller_server = ServeOnPty(rig->faults_, clock);
  if (!controller_server) return std::unexpected(controller_server.error());
  rig->controller_ = std::move(*controller_server);
  rig->config_.traverse.port = rig->controller_->port();

  if (options.rig.scanner.driver == ScannerKind::kDsa3217) {
    auto server = ServeOnTcp(std::make_shared<Dsa3217Device>(rig->tunnel_), clock);
    if (!server) return std::unexpected(server.error());
    rig->scanner_ = std::move(*server);
  } else {
    StreamerDeviceOptions o;
    bool volts = false;
    for (const auto& c : map.conversion)
      volts = volts || c.kind != ChannelConversion::Kind::kIdentity;
    o.payload = volts ? streamer::PayloadType::kVoltsF32 : streamer::PayloadType::kPascalF32;
    auto server = ServeOnPty(std::make_shared<StreamerDevice>(rig->tunnel_, o), clock);
    if (!server) return std::unexpected(server.error());
    rig->scanner_ = std::move(*server);
  }
  rig->config_.scanner.port = rig->scanner_->port();
  return rig;
}

SimulatedRig::~SimulatedRig() { Stop(); }

void SimulatedRig::Stop() {
  if (scanner_) scanner_->Stop();
  if (controller_) controller_->Stop();
}

void SimulatedRig::InjectFault(RigFault fault, int motor) {
  ScheduleFault(fault, motor, clock_->Now());
}

void SimulatedRig::ScheduleFault(RigFault fault, int motor, Nanoseconds at) {
  controller_->WithDevice([&](SimulatedDevice&) { faults_->Schedule(fault, motor, at); });
}

void SimulatedRig::ClearFaults() {
  controller_->WithDevice([&](SimulatedDevice&) {
    SimulatedDevice& d = faults_->inner();
    if (auto* vxm = dynamic_cast<VxmDevice*>(&d)) vxm->ClearFaults();
    if (auto* g = dynamic_cast<GrblDevice*>(&d)) g->ClearFaults();
  });
}

bool SimulatedRig::MotorsMoving() {
  bool moving = false;
  const Nanoseconds now = clock_->Now();
  controller_->WithDevice([&](SimulatedDevice&) {
    SimulatedDevice& d = faults_->inner();
    if (auto* vxm = dynamic_cast<VxmDevice*>(&d)) {
      vxm->Receive({}, now);  // brings the model to `now`; output stays for the server
      moving = vxm->running();
    } else if (auto* g = dynamic_cast<GrblDevice*>(&d)) {
      const auto s = g->Snapshot(now);
      moving = s.state == grbl::MachineState::kRun || s.state == grbl::MachineState::kJog ||
               s.state == grbl::MachineState::kHome;
    }
  });
  return moving;
}

StageAngles SimulatedRig::TrueStage() const {
  const TraverseConfig& axes = config_.traverse.axes;
  return StageAngles{
      axes.pitch.home_deg + positions_->Get(axes.pitch.motor) / axes.pitch.steps_per_degree,
      axes.yaw.home_deg + positions_->Get(axes.yaw.motor) / axes.yaw.steps_per_degree};
}

}  // namespace probecal::traverse
