// The whole rig against its simulators over a real pseudo-terminal and loopback TCP, in virtual
// time (issue #3 acceptance 2 and 3): home, visit a 5 x 5 grid and sample at each point; then each
// injected fault in the middle of a move.
#include "probecal/traverse/simulated_rig.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "probecal/core/units.hpp"
#include "probecal/traverse/rig.hpp"

namespace probecal::traverse {
namespace {

struct Combination {
  ControllerKind controller;
  ScannerKind scanner;
};

std::string Name(const ::testing::TestParamInfo<Combination>& info) {
  return std::string(info.param.controller == ControllerKind::kVxm ? "Vxm" : "Grbl") +
         (info.param.scanner == ScannerKind::kDsa3217 ? "Dsa3217" : "Streamer");
}

class SimulatedRigTest : public ::testing::TestWithParam<Combination> {
 protected:
  void SetUp() override {
    SimulatedRigOptions o;
    o.rig = DefaultSimulatedRigConfig(GetParam().controller, GetParam().scanner);
    o.rig.traverse.reply_timeout_ms = 200;
    o.tunnel.noise_pa = 0.2;
    auto sim = SimulatedRig::Start(o, clock_);
    ASSERT_TRUE(sim) << sim.error().ToString();
    sim_ = std::move(*sim);
    auto rig = OpenRig(sim_->config(), clock_);
    ASSERT_TRUE(rig) << rig.error().ToString();
    rig_ = std::move(*rig);
    auto ok = ConnectRig(rig_);
    ASSERT_TRUE(ok) << ok.error().ToString();
  }

  std::shared_ptr<VirtualClock> clock_ = std::make_shared<VirtualClock>();
  std::unique_ptr<SimulatedRig> sim_;
  Rig rig_;
};

TEST_P(SimulatedRigTest, HomesVisitsAGridAndSamples) {
  ASSERT_TRUE(rig_.traverse->Home());
  const TraverseConfig& cfg = rig_.traverse->config();
  const double step_deg = 1.0 / cfg.pitch.steps_per_degree;
  const HemisphereProbeModel probe;
  for (double alpha : {-12.0, -6.0, 0.0, 6.0, 12.0}) {
    for (double beta : {-12.0, -6.0, 0.0, 6.0, 12.0}) {
      auto moved = rig_.traverse->MoveToFlow(alpha, beta);
      ASSERT_TRUE(moved) << moved.error().ToString();
      const StageAngles want =
          cfg.kinematics.StageFromFlow(FlowAngles{units::DegToRad(alpha), units::DegToRad(beta)});
      auto st = rig_.traverse->QueryStatus();
      ASSERT_TRUE(st) << st.error().ToString();
      // Reported positions equal the commanded ones to one step, and the simulated stage
      // really stands there.
      EXPECT_NEAR(st->pitch.position_deg, want.pitch_deg, step_deg);
      EXPECT_NEAR(st->yaw.position_deg, want.yaw_deg, step_deg);
      EXPECT_NEAR(sim_->TrueStage().pitch_deg, st->pitch.position_deg, step_deg);
      EXPECT_NEAR(sim_->TrueStage().yaw_deg, st->yaw.position_deg, step_deg);
      EXPECT_NEAR(units::RadToDeg(st->flow.alpha_rad), alpha, 2 * step_deg);
      EXPECT_NEAR(units::RadToDeg(st->flow.beta_rad), beta, 2 * step_deg);
      clock_->SleepFor(std::chrono::seconds(2));  // settle: > 10 tube time constants
      auto samples = SampleRig(rig_, 0.5);
      ASSERT_TRUE(samples) << samples.error().ToString();
      ASSERT_EQ(samples->size(), 50U);
      EXPECT_EQ(samples->flags, 0U);
      // The pressures are those of the probe at the angles reached (noise and zero offsets of
      // a few pascals on q = 600 Pa).
      double q = 0.0, down = 0.0, right = 0.0;
      for (std::size_t i = 0; i < samples->size(); ++i) {
        q += samples->dynamic_pa[i];
        down += samples->hole_pa[3][i];
        right += samples->hole_pa[1][i];
      }
      const HolePressures model = probe.Pressures(st->flow, 1.0, 0.0);
      EXPECT_NEAR(down / q, model.down, 0.01);
      EXPECT_NEAR(right / q, model.right, 0.01);
    }
  }
}

// Issue 17 acceptance 3, on the VXM and GRBL simulators over a pseudo-terminal: a refused target
// (either axis beyond its soft limits, a target outside them right after homing on the switches,
// a flow angle the stage cannot reach, a number no stage has) leaves both motors where they
// stood; after homing every accepted target lies inside the limits.
TEST_P(SimulatedRigTest, RefusedTargetsMoveNeitherMotorAndAcceptedOnesLieInside) {
  ASSERT_TRUE(rig_.traverse->Home());
  const TraverseConfig& cfg = rig_.traverse->config();
  const double step_deg = 1.0 / cfg.pitch.steps_per_degree;
  const auto refused_and_still = [&](StageAngles target, bool flow) {
    const StageAngles before = sim_->TrueStage();
    auto st0 = rig_.traverse->QueryStatus();
    ASSERT_TRUE(st0);
    auto r = flow ? rig_.traverse->MoveToFlow(target.pitch_deg, target.yaw_deg)
                  : rig_.traverse->MoveToStage(target);
    ASSERT_FALSE(r) << target.pitch_deg << ", " << target.yaw_deg;
    EXPECT_EQ(r.error().code, ErrorCode::kInvalidArgument) << r.error().ToString();
    EXPECT_FALSE(sim_->MotorsMoving());
    const StageAngles after = sim_->TrueStage();
    EXPECT_EQ(after.pitch_deg, before.pitch_deg);
    EXPECT_EQ(after.yaw_deg, before.yaw_deg);
    auto st1 = rig_.traverse->QueryStatus();
    ASSERT_TRUE(st1);
    EXPECT_EQ(st1->pitch.position_steps, st0->pitch.position_steps);
    EXPECT_EQ(st1->yaw.position_steps, st0->yaw.position_steps);
  };
  const double p_hi = cfg.pitch.max_deg, y_lo = cfg.yaw.min_deg;
  // On the switches, outside the window: targets that end outside it are refused.
  refused_and_still({0.0, y_lo - 0.5}, false);
  refused_and_still({cfg.pitch.min_deg - 0.5, 3.0}, false);
  refused_and_still({5.0, y_lo - 2.0}, false);
  ASSERT_TRUE(rig_.traverse->MoveToStage({1.0, 2.0}));
  // Inside: either axis beyond, huge and non-finite targets, an unreachable flow angle.
  refused_and_still({p_hi + 0.1, 0.0}, false);
  refused_and_still({0.0, y_lo - 0.1}, false);
  refused_and_still({5.0, y_lo - 1.0}, false);
  refused_and_still({1e300, 0.0}, false);
  refused_and_still({0.0, std::nan("")}, false);
  refused_and_still({80.0, 0.0}, true);
  for (const StageAngles t : {StageAngles{p_hi, cfg.yaw.max_deg}, StageAngles{-3.0, y_lo}}) {
    ASSERT_TRUE(rig_.traverse->MoveToStage(t));
    const StageAngles at = sim_->TrueStage();
    EXPECT_GE(at.pitch_deg, cfg.pitch.min_deg - step_deg);
    EXPECT_LE(at.pitch_deg, cfg.pitch.max_deg + step_deg);
    EXPECT_GE(at.yaw_deg, cfg.yaw.min_deg - step_deg);
    EXPECT_LE(at.yaw_deg, cfg.yaw.max_deg + step_deg);
  }
}

INSTANTIATE_TEST_SUITE_P(Rig, SimulatedRigTest,
                         ::testing::Values(Combination{ControllerKind::kVxm, ScannerKind::kDsa3217},
                                           Combination{ControllerKind::kGrbl,
                                                       ScannerKind::kSerialStreamer}),
                         Name);

// Acceptance 3: each fault, injected by the simulator in the middle of a pitch move.
struct FaultCase {
  ControllerKind controller;
  RigFault fault;
};

class RigFaultTest : public ::testing::TestWithParam<FaultCase> {};

TEST_P(RigFaultTest, StopsReportsOnceUnhomesAndNeverHangs) {
  const auto real_start = std::chrono::steady_clock::now();
  auto clock = std::make_shared<VirtualClock>();
  SimulatedRigOptions o;
  o.rig = DefaultSimulatedRigConfig(GetParam().controller, ScannerKind::kDsa3217);
  o.rig.traverse.reply_timeout_ms = 200;
  auto sim = SimulatedRig::Start(o, clock);
  ASSERT_TRUE(sim) << sim.error().ToString();
  auto rig = OpenRig((*sim)->config(), clock);
  ASSERT_TRUE(rig) << rig.error().ToString();
  ASSERT_TRUE(ConnectRig(*rig));
  ASSERT_TRUE(rig->traverse->Home());
  ASSERT_TRUE(rig->traverse->MoveToStage({-10.0, 0.0}));
  // A 20 deg move at 6 deg/s takes about 3.5 s; the fault comes 1 s into it.
  const Nanoseconds t0 = clock->Now();
  (*sim)->ScheduleFault(GetParam().fault, 1, t0 + std::chrono::seconds(1));
  auto moved = rig->traverse->MoveToStage({10.0, 0.0});
  ASSERT_FALSE(moved) << "the move succeeded despite " << ToString(GetParam().fault);
  const Error& e = moved.error();
  // One clear error naming the port.
  EXPECT_EQ(e.file, (*sim)->config().traverse.port) << e.ToString();
  EXPECT_NE(e.ToString().find((*sim)->config().traverse.port), std::string::npos);
  // Detected within a bounded (virtual) time: the planned move time plus the timeout margins.
  EXPECT_LT(ToSeconds(clock->Now() - t0), 1.5 * 3.6 + 2.0 + 1.0) << e.ToString();
  // The traverse is halted and refuses to move until homed again.
  EXPECT_TRUE(rig->traverse->halted());
  auto again = rig->traverse->MoveToStage({0.0, 0.0});
  ASSERT_FALSE(again);
  EXPECT_NE(again.error().message.find("halted"), std::string::npos);
  // Motion stops within a bounded time.
  clock->SleepFor(std::chrono::seconds(5));
  EXPECT_FALSE((*sim)->MotorsMoving()) << ToString(GetParam().fault);
  // Where the controller still answers, it reports the axis unhomed.
  if (GetParam().fault != RigFault::kNoReply && GetParam().fault != RigFault::kDisconnect) {
    (*sim)->ClearFaults();
    auto st = rig->traverse->QueryStatus();
    if (st) {
      EXPECT_FALSE(st->pitch.homed);
    }
  }
  // No test can hang: everything above is bounded by short real-time timeouts.
  EXPECT_LT(std::chrono::steady_clock::now() - real_start, std::chrono::seconds(20));
}

std::string FaultName(const ::testing::TestParamInfo<FaultCase>& info) {
  std::string f(ToString(info.param.fault));
  for (char& c : f) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return std::string(info.param.controller == ControllerKind::kVxm ? "Vxm_" : "Grbl_") + f;
}

INSTANTIATE_TEST_SUITE_P(Rig, RigFaultTest,
                         ::testing::Values(FaultCase{ControllerKind::kVxm, RigFault::kNoReply},
                                           FaultCase{ControllerKind::kVxm, RigFault::kGarbage},
                                           FaultCase{ControllerKind::kVxm, RigFault::kDisconnect},
                                           FaultCase{ControllerKind::kVxm, RigFault::kLimitTrip},
                                           FaultCase{ControllerKind::kVxm, RigFault::kStall},
                                           FaultCase{ControllerKind::kVxm, RigFault::kEStop},
                                           FaultCase{ControllerKind::kGrbl, RigFault::kNoReply},
                                           FaultCase{ControllerKind::kGrbl, RigFault::kGarbage},
                                           FaultCase{ControllerKind::kGrbl, RigFault::kDisconnect},
                                           FaultCase{ControllerKind::kGrbl, RigFault::kLimitTrip},
                                           FaultCase{ControllerKind::kGrbl, RigFault::kStall},
                                           FaultCase{ControllerKind::kGrbl, RigFault::kEStop}),
                         FaultName);

}  // namespace
}  // namespace probecal::traverse
