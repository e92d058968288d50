// A complete simulated rig in one process: a simulated controller (Velmex VXM or GRBL) on a
// pseudo-terminal, a simulated scanner (DSA3217 on loopback TCP, or the serial streamer on a
// pseudo-terminal) measuring a probe in a tunnel on that traverse. config() is a RigConfig whose
// ports point at the simulators, so the rig is opened exactly like the real one (OpenRig) and the
// drivers talk real bytes over real file descriptors. Runs on any Clock; virtual time in tests.
#pragma once

#include <memory>
#include <string>

#include "probecal/core/clock.hpp"
#include "probecal/core/error.hpp"
#include "probecal/traverse/probe_in_tunnel.hpp"
#include "probecal/traverse/rig_config.hpp"
#include "probecal/traverse/simulated_device.hpp"

namespace probecal::traverse {

// The six faults the simulators can inject (issue #3): see InjectFault.
enum class RigFault { kNoReply, kGarbage, kDisconnect, kLimitTrip, kStall, kEStop };
std::string_view ToString(RigFault fault);

// A sensible rig for simulation and demos: Vexta 0.36 deg motors with 10:1 gearing
// (27.78 steps/deg), pitch -16..16 deg, yaw -19..19 deg, yaw outer, five holes and the tunnel
// total on channels 0..5, ports left empty.
RigConfig DefaultSimulatedRigConfig(ControllerKind controller, ScannerKind scanner);

struct SimulatedRigOptions {
  RigConfig rig = DefaultSimulatedRigConfig(ControllerKind::kVxm, ScannerKind::kDsa3217);
  std::shared_ptr<const ProbeModel> probe;  // default: the potential-flow hemisphere
  TunnelConditions tunnel;
  double zero_offset_pa = 1.5;  // transducer zero offsets, +- this (deterministic)
};

class SimulatedRig {
 public:
  static Result<std::unique_ptr<SimulatedRig>> Start(SimulatedRigOptions options,
                                                     std::shared_ptr<Clock> clock);
  ~SimulatedRig();

  // The options' rig configuration with the simulators' ports filled in.
  [[nodiscard]] const RigConfig& config() const { return config_; }
  [[nodiscard]] FlowAngles CurrentFlow() const { return tunnel_->CurrentFlow(); }
  [[nodiscard]] const ProbeInTunnel& tunnel() const { return *tunnel_; }
  // Tunnel on/off (probe covered for a zero reading) and per-point determinism: see
  // ProbeInTunnel::SetFlow and BeginPoint.
  void SetFlow(bool on) { tunnel_->SetFlow(on); }
  void BeginPoint(std::uint64_t key) { tunnel_->BeginPoint(key, clock_->Now()); }

  // Faults of the motion controller: kNoReply (silent, motion goes on), kGarbage (next replies
  // garbled), kDisconnect (the port vanishes), kLimitTrip (a limit switch of `motor` trips now),
  // kStall (`motor` stops stepping while the controller reports busy), kEStop (everything stops,
  // the controller resets). ClearFaults undoes the first three.
  void InjectFault(RigFault fault, int motor = 1);
  // The same at clock time `at` (fired by the simulator itself, e.g. in the middle of a move).
  void ScheduleFault(RigFault fault, int motor, Nanoseconds at);
  void ClearFaults();
  // True while any simulated motor is moving.
  [[nodiscard]] bool MotorsMoving();
  // Stage reading of the simulated stages (deg), from the true motor positions.
  [[nodiscard]] StageAngles TrueStage() const;

  void Stop();

 private:
  class FaultScheduler;
  SimulatedRig() = default;
  RigConfig config_;
  std::shared_ptr<Clock> clock_;
  std::shared_ptr<MotorPositions> positions_;
  std::shared_ptr<ProbeInTunnel> tunnel_;
  std::shared_ptr<FaultScheduler> faults_;
  std::unique_ptr<DeviceServer> controller_;
  std::unique_ptr<DeviceServer> scanner_;
};

}  // namespace probecal::traverse
