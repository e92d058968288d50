// Axis and traverse layer on an in-memory controller in virtual time: degrees <-> steps, soft
// limits, backlash, homing before moves, and the fault rules (halt, unhomed, reported once).
#include "probecal/traverse/pitch_yaw_traverse.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "fake_motion_controller.hpp"
#include "probecal/core/units.hpp"

namespace probecal::traverse {
namespace {

using testing::FakeMotionController;

TraverseConfig Config() {
  TraverseConfig c;
  c.pitch.name = "pitch";
  c.pitch.motor = 1;
  c.pitch.steps_per_degree = 10.0 / 0.36;  // 0.36 deg motor, 10:1 gear
  c.pitch.home_deg = -25.0;
  c.yaw = c.pitch;
  c.yaw.name = "yaw";
  c.yaw.motor = 2;
  c.yaw.min_deg = -30.0;
  c.yaw.max_deg = 30.0;
  c.yaw.home_deg = -35.0;
  return c;
}

struct Rig {
  std::shared_ptr<VirtualClock> clock = std::make_shared<VirtualClock>();
  FakeMotionController* fake = nullptr;
  std::unique_ptr<PitchYawTraverse> traverse;

  explicit Rig(TraverseConfig config = Config()) {
    auto c = std::make_unique<FakeMotionController>(clock);
    fake = c.get();
    traverse = std::make_unique<PitchYawTraverse>(std::move(c), std::move(config), clock);
  }
};

TEST(PitchYawTraverse, HomesThenReachesStageAndFlowAngles) {
  Rig rig;
  ASSERT_TRUE(rig.traverse->Connect());
  // No move before homing.
  auto early = rig.traverse->MoveToStage({1.0, 1.0});
  ASSERT_FALSE(early);
  EXPECT_EQ(early.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(early.error().ToString().find("fake:traverse"), std::string::npos);
  ASSERT_TRUE(rig.traverse->Home());
  auto st = rig.traverse->QueryStatus();
  ASSERT_TRUE(st);
  EXPECT_TRUE(st->pitch.homed && st->yaw.homed);
  EXPECT_DOUBLE_EQ(st->pitch.position_deg, -25.0);
  ASSERT_TRUE(rig.traverse->MoveToStage({3.6, -7.2}));
  st = rig.traverse->QueryStatus();
  EXPECT_EQ(st->pitch.position_steps, std::llround((3.6 + 25.0) * 10.0 / 0.36));
  EXPECT_NEAR(st->pitch.position_deg, 3.6, 0.018 + 1e-9);  // half a step
  EXPECT_NEAR(st->yaw.position_deg, -7.2, 0.018 + 1e-9);
  ASSERT_TRUE(rig.traverse->MoveToFlow(10.0, -5.0));
  st = rig.traverse->QueryStatus();
  const double step = 0.036;  // one motor step in stage degrees
  EXPECT_NEAR(units::RadToDeg(st->flow.alpha_rad), 10.0, step);
  EXPECT_NEAR(units::RadToDeg(st->flow.beta_rad), -5.0, step);
}

TEST(PitchYawTraverse, SoftLimitsAndBacklash) {
  TraverseConfig c = Config();
  c.pitch.backlash_deg = 0.5;
  Rig rig(c);
  ASSERT_TRUE(rig.traverse->Connect());
  ASSERT_TRUE(rig.traverse->Home());
  auto far = rig.traverse->MoveToStage({25.0, 0.0});
  ASSERT_FALSE(far);
  EXPECT_NE(far.error().message.find("soft limits"), std::string::npos);
  EXPECT_FALSE(rig.traverse->halted());  // a refused request is not a fault
  ASSERT_TRUE(rig.traverse->MoveToStage({5.0, 0.0}));
  const int before = rig.fake->moves;
  ASSERT_TRUE(rig.traverse->MoveToStage({2.0, 0.0}));  // downwards: overshoot, then approach
  EXPECT_EQ(rig.fake->moves - before, 2);
  EXPECT_NEAR(rig.traverse->QueryStatus()->pitch.position_deg, 2.0, 1e-9);
  const int again = rig.fake->moves;
  ASSERT_TRUE(rig.traverse->MoveToStage({4.0, 0.0}));  // upwards: straight in
  EXPECT_EQ(rig.fake->moves - again, 1);
}

// Issue #8 (found jogging the simulated rig from the Rig panel): the reference switches lie
// beyond the soft limits, so right after homing a jog (Reach::kRetreat) of one axis must move it
// towards the range in steps of any size, and must leave the other axis standing at its switch.
// Issue 17: a target (move, flow, sweep point) must lie inside the limits also from there.
TEST(PitchYawTraverse, FromBeyondTheSoftLimitsOnlyJogsRetreatAndTargetsLieInside) {
  using Reach = probecal::traverse::Axis::Reach;
  Rig rig;  // pitch home -25, limits [-20, 20]; yaw home -35, limits [-30, 30]
  ASSERT_TRUE(rig.traverse->Connect());
  ASSERT_TRUE(rig.traverse->Home());
  const int before = rig.fake->moves;
  // A target outside the window is refused from the switch too, and nothing moves.
  auto outside = rig.traverse->MoveToStage({-24.0, -35.0});
  ASSERT_FALSE(outside);
  EXPECT_EQ(outside.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(outside.error().message.find("must end inside them"), std::string::npos)
      << outside.error().message;
  EXPECT_EQ(rig.fake->moves, before);
  ASSERT_TRUE(rig.traverse->MoveToStage({-24.0, -35.0}, {}, Reach::kRetreat));  // a jog up
  EXPECT_EQ(rig.fake->moves - before, 1);
  auto st = rig.traverse->QueryStatus();
  EXPECT_NEAR(st->pitch.position_deg, -24.0, 0.018 + 1e-9);
  EXPECT_DOUBLE_EQ(st->yaw.position_deg, -35.0);
  auto away = rig.traverse->MoveToStage({-24.5, -35.0}, {}, Reach::kRetreat);  // back down
  ASSERT_FALSE(away);
  EXPECT_EQ(away.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(away.error().message.find("a jog may step towards them"), std::string::npos)
      << away.error().message;
  EXPECT_FALSE(rig.traverse->halted());
  ASSERT_TRUE(rig.traverse->MoveToStage({-24.0, -31.0}, {}, Reach::kRetreat));  // yaw up
  ASSERT_TRUE(rig.traverse->MoveToStage({0.0, 0.0}));  // a target inside the range
  auto out = rig.traverse->MoveToStage({-21.0, 0.0}, {}, Reach::kRetreat);  // inside: no way out
  ASSERT_FALSE(out);
  EXPECT_EQ(out.error().message.find("a jog may"), std::string::npos);
  EXPECT_NE(out.error().message.find("soft limits"), std::string::npos);
  EXPECT_FALSE(rig.traverse->MoveToStage({std::nan(""), 0.0}));
  EXPECT_FALSE(rig.traverse->MoveToStage({0.0, INFINITY}));
}

TEST(PitchYawTraverse, LostReplyHaltsUnhomesAndIsReportedOnce) {
  Rig rig;
  ASSERT_TRUE(rig.traverse->Connect());
  ASSERT_TRUE(rig.traverse->Home());
  rig.fake->lose_replies = true;
  auto r = rig.traverse->MoveToStage({1.0, 2.0});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().file, "fake:traverse");
  EXPECT_NE(r.error().message.find("no reply"), std::string::npos);
  EXPECT_TRUE(rig.traverse->halted());
  rig.fake->lose_replies = false;
  auto again = rig.traverse->MoveToStage({1.0, 2.0});
  ASSERT_FALSE(again);
  EXPECT_NE(again.error().message.find("halted"), std::string::npos);
  EXPECT_FALSE(rig.traverse->QueryStatus()->pitch.homed);
  ASSERT_TRUE(rig.traverse->Home());  // homing clears the halt
  EXPECT_TRUE(rig.traverse->MoveToStage({1.0, 2.0}));
}

TEST(PitchYawTraverse, StallTimesOutKillsAndUnhomes) {
  Rig rig;
  ASSERT_TRUE(rig.traverse->Connect());
  ASSERT_TRUE(rig.traverse->Home());
  rig.fake->motors_[1].stalled = true;
  const Nanoseconds t0 = rig.clock->Now();
  auto r = rig.traverse->MoveToStage({10.0, 0.0});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("stalled"), std::string::npos);
  EXPECT_GE(rig.fake->kills, 1);
  // Bounded: factor 1.5 x planned time (35 deg at 5 deg/s + ramp) + 2 s margin.
  EXPECT_LT(ToSeconds(rig.clock->Now() - t0), 1.5 * (35.0 / 5.0 + 0.25) + 2.0 + 0.1);
  EXPECT_TRUE(rig.traverse->halted());
}

TEST(PitchYawTraverse, LimitHitIsAFault) {
  Rig rig;
  ASSERT_TRUE(rig.traverse->Connect());
  ASSERT_TRUE(rig.traverse->Home());
  rig.fake->motors_[2].limit_at = std::llround((5.0 + 35.0) * 10.0 / 0.36);
  auto r = rig.traverse->MoveToStage({0.0, 10.0});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("limit switch +"), std::string::npos);
  EXPECT_NE(r.error().message.find("axis yaw"), std::string::npos);
  EXPECT_GE(rig.fake->stops, 1);  // both axes stopped
  EXPECT_FALSE(rig.traverse->QueryStatus()->yaw.homed);
}

TEST(PitchYawTraverse, StopRequestDeceleratesAndKeepsTheReference) {
  Rig rig;
  ASSERT_TRUE(rig.traverse->Connect());
  ASSERT_TRUE(rig.traverse->Home());
  std::stop_source source;
  source.request_stop();
  auto r = rig.traverse->MoveToStage({15.0, 0.0}, source.get_token());
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kCancelled);
  EXPECT_FALSE(rig.traverse->halted());
  auto st = rig.traverse->QueryStatus();
  EXPECT_FALSE(st->pitch.moving);
  EXPECT_TRUE(st->pitch.homed);
}

// Issue #8: the latched emergency stop kills a move at the next poll (not a decelerating stop),
// unhomes both axes, refuses moves while latched and after release until the traverse is homed.
TEST(PitchYawTraverse, LatchedEmergencyStopKillsTheMoveAndRefusesUntilHomed) {
  Rig rig;
  ASSERT_TRUE(rig.traverse->Connect());
  ASSERT_TRUE(rig.traverse->Home());
  auto estop = std::make_shared<EmergencyStop>();
  rig.traverse->SetEmergencyStop(estop);
  // Pressed 1 s into the move, on the clock itself (quiescers run at every advance).
  const Nanoseconds press = rig.clock->Now() + FromSeconds(1.0);
  const int id = rig.clock->AddQuiescer([&] {
    if (!estop->latched() && rig.clock->Now() >= press) estop->Trigger(rig.clock->Now());
  });
  const auto r = rig.traverse->MoveToStage({15.0, 0.0});
  rig.clock->RemoveQuiescer(id);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kCancelled);
  EXPECT_NE(r.error().message.find("emergency stop"), std::string::npos) << r.error().message;
  EXPECT_EQ(rig.fake->kills, 1);
  EXPECT_EQ(rig.fake->stops, 0);  // killed, not decelerated
  ASSERT_TRUE(estop->killed_at().has_value());
  EXPECT_LE(ToSeconds(*estop->killed_at() - estop->triggered_at()),
            rig.traverse->config().pitch.poll_interval_s + 1e-9);
  auto st = rig.traverse->QueryStatus();
  ASSERT_TRUE(st);
  EXPECT_FALSE(st->pitch.moving);
  EXPECT_FALSE(st->pitch.homed);
  EXPECT_FALSE(st->yaw.homed);
  EXPECT_LT(st->pitch.position_deg, 0.0);  // stopped on the way from -25 to 15 deg

  auto latched = rig.traverse->Home();
  ASSERT_FALSE(latched);
  EXPECT_NE(latched.error().message.find("release"), std::string::npos);
  estop->Release();
  auto unhomed = rig.traverse->MoveToStage({15.0, 0.0});
  ASSERT_FALSE(unhomed);
  EXPECT_NE(unhomed.error().message.find("home"), std::string::npos);
  ASSERT_TRUE(rig.traverse->Home());
  EXPECT_TRUE(rig.traverse->MoveToStage({15.0, 0.0}));
}

// Issue 23: a move-to is checked against both axes' soft limits before either moves (a yaw out
// of range used to leave pitch already moved), and a flow-angle target lands on the stage
// angles of the kinematics within one motor step.
TEST(PitchYawTraverse, MoveToChecksBothAxesBeforeEitherMoves) {
  Rig rig;
  ASSERT_TRUE(rig.traverse->Connect());
  ASSERT_TRUE(rig.traverse->Home());
  ASSERT_TRUE(rig.traverse->MoveToStage({2.0, 1.0}));
  const auto before = rig.traverse->QueryStatus();
  ASSERT_TRUE(before);
  auto r = rig.traverse->MoveToStage({10.0, 45.0});  // yaw beyond +30
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("yaw"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("soft limits"), std::string::npos) << r.error().message;
  const auto after = rig.traverse->QueryStatus();
  ASSERT_TRUE(after);
  EXPECT_EQ(after->pitch.position_steps, before->pitch.position_steps);  // nothing moved
  EXPECT_EQ(after->yaw.position_steps, before->yaw.position_steps);
  EXPECT_FALSE(rig.traverse->halted());  // a refusal, not a fault
  EXPECT_FALSE(rig.traverse->MoveToStage({std::nan(""), 0.0}));
  for (const auto& [alpha, beta] : {std::pair{5.0, -3.0}, std::pair{-12.0, 8.5}}) {
    ASSERT_TRUE(rig.traverse->MoveToFlow(alpha, beta));
    const StageAngles want = rig.traverse->config().kinematics.StageFromFlow(
        FlowAngles{units::DegToRad(alpha), units::DegToRad(beta)});
    const auto st = rig.traverse->QueryStatus();
    ASSERT_TRUE(st);
    const double step = 1.0 / rig.traverse->config().pitch.steps_per_degree;
    EXPECT_NEAR(st->pitch.position_deg, want.pitch_deg, step);
    EXPECT_NEAR(st->yaw.position_deg, want.yaw_deg, step);
    EXPECT_NEAR(units::RadToDeg(st->flow.alpha_rad), alpha, 2.0 * step);
    EXPECT_NEAR(units::RadToDeg(st->flow.beta_rad), beta, 2.0 * step);
  }
}

// Issue 23: an emergency stop pressed while the stage stands still unhomes both axes (no move
// needs to see it), KillForEmergencyStop sends the kill even then, and a refused move names the
// first reason that applies: the latch, then (after release) the missing reference run.
TEST(PitchYawTraverse, EmergencyStopAtStandstillUnhomesAndNamesTheFirstReason) {
  Rig rig;
  auto estop = std::make_shared<EmergencyStop>();
  rig.traverse->SetEmergencyStop(estop);
  ASSERT_TRUE(rig.traverse->Connect());
  ASSERT_TRUE(rig.traverse->Home());
  ASSERT_TRUE(rig.traverse->MoveToStage({5.0, -3.0}));
  estop->Trigger(rig.clock->Now());  // from the GUI thread: nothing runs on the traverse
  auto st = rig.traverse->QueryStatus();
  ASSERT_TRUE(st);
  EXPECT_FALSE(st->pitch.homed);
  EXPECT_FALSE(st->yaw.homed);
  EXPECT_FALSE(st->positions_known());
  EXPECT_FALSE(st->pitch.known_position_deg().has_value());
  ASSERT_TRUE(rig.traverse->KillForEmergencyStop());
  EXPECT_EQ(rig.fake->kills, 1);
  EXPECT_TRUE(estop->killed_at().has_value());
  for (int attempt = 0; attempt < 2; ++attempt) {  // latched: the latch, not "not homed"
    auto r = rig.traverse->MoveToStage({6.0, -3.0});
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("emergency stop latched"), std::string::npos)
        << r.error().message;
    auto h = rig.traverse->Home();
    ASSERT_FALSE(h);
    EXPECT_NE(h.error().message.find("emergency stop latched"), std::string::npos);
  }
  estop->Release();
  auto r = rig.traverse->MoveToStage({6.0, -3.0});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("not homed"), std::string::npos) << r.error().message;
  ASSERT_TRUE(rig.traverse->Home());
  st = rig.traverse->QueryStatus();
  ASSERT_TRUE(st);
  EXPECT_TRUE(st->positions_known());
  EXPECT_TRUE(rig.traverse->MoveToStage({6.0, -3.0}));
  // A second press unhomes again (every press counts, not only the first).
  estop->Trigger(rig.clock->Now());
  estop->Release();
  EXPECT_FALSE(rig.traverse->QueryStatus()->pitch.homed);
  EXPECT_FALSE(rig.traverse->MoveToStage({7.0, -3.0}));
}

// Issue 23: pressed during the reference run, the run is killed and no position is claimed.
TEST(PitchYawTraverse, EmergencyStopDuringHomeLeavesPositionsUnknown) {
  Rig rig;
  auto estop = std::make_shared<EmergencyStop>();
  rig.traverse->SetEmergencyStop(estop);
  std::vector<TraverseStatus> seen;
  rig.traverse->SetMotionObserver([&](const TraverseStatus& s) { seen.push_back(s); });
  ASSERT_TRUE(rig.traverse->Connect());
  const Nanoseconds press = rig.clock->Now() + FromSeconds(0.7);
  const int id = rig.clock->AddQuiescer([&] {
    if (!estop->latched() && rig.clock->Now() >= press) estop->Trigger(rig.clock->Now());
  });
  auto h = rig.traverse->Home();
  rig.clock->RemoveQuiescer(id);
  ASSERT_FALSE(h);
  EXPECT_NE(h.error().message.find("emergency stop"), std::string::npos) << h.error().message;
  EXPECT_EQ(rig.fake->kills, 1);
  EXPECT_FALSE(seen.empty());  // the run was shown while it ran
  for (const TraverseStatus& s : seen) EXPECT_FALSE(s.positions_known());
  auto st = rig.traverse->QueryStatus();
  ASSERT_TRUE(st);
  EXPECT_FALSE(st->pitch.moving);
  EXPECT_FALSE(st->positions_known());
}

// Issue #8: the motion observer shows a move while it runs (the Rig panel's live positions):
// one call per poll with both axes, the moving one advancing. Issue 23: the reference runs are
// shown too (the display froze during Home), every axis unhomed, so no position known, until its
// own run has ended.
TEST(PitchYawTraverse, MotionObserverFollowsTheMoveWithBothAxes) {
  Rig rig;
  std::vector<TraverseStatus> seen;
  rig.traverse->SetMotionObserver([&](const TraverseStatus& s) { seen.push_back(s); });
  ASSERT_TRUE(rig.traverse->Connect());
  ASSERT_TRUE(rig.traverse->Home());
  std::size_t homing_pitch = 0, homing_yaw = 0;
  for (const TraverseStatus& s : seen) {
    EXPECT_FALSE(s.positions_known());
    if (s.pitch.moving) {
      ++homing_pitch;
      EXPECT_FALSE(s.pitch.homed || s.yaw.homed);  // pitch first, yaw after
      EXPECT_FALSE(s.pitch.known_position_deg().has_value());
    }
    if (s.yaw.moving) {
      ++homing_yaw;
      EXPECT_TRUE(s.pitch.homed);
      EXPECT_FALSE(s.yaw.homed);
    }
  }
  EXPECT_GT(homing_pitch, 5u);
  EXPECT_GT(homing_yaw, 5u);
  seen.clear();
  ASSERT_TRUE(rig.traverse->MoveToStage({15.0, 5.0}));
  ASSERT_GT(seen.size(), 20u);  // 40 + 40 deg at 5 deg/s, polled every 50 ms
  std::size_t pitch_moving = 0;
  std::size_t yaw_moving = 0;
  for (std::size_t i = 0; i < seen.size(); ++i) {
    const TraverseStatus& s = seen[i];
    EXPECT_TRUE(s.pitch.homed && s.yaw.homed);
    if (i > 0) {  // pitch first, then yaw, each only forwards (approach from below)
      EXPECT_GE(s.pitch.position_deg, seen[i - 1].pitch.position_deg);
      EXPECT_GE(s.yaw.position_deg, seen[i - 1].yaw.position_deg);
    }
    if (s.pitch.moving) {
      ++pitch_moving;
      EXPECT_DOUBLE_EQ(s.yaw.position_deg, -35.0);  // yaw waits at its home switch
      EXPECT_GT(s.pitch.position_deg, -25.0 - 1e-9);
      EXPECT_LT(s.pitch.position_deg, 15.0 + 1e-9);
    }
    if (s.yaw.moving) {
      ++yaw_moving;
      EXPECT_NEAR(s.pitch.position_deg, 15.0, 0.02);
      EXPECT_LT(s.yaw.position_deg, 5.0 + 1e-9);
    }
    const FlowAngles flow = rig.traverse->config().kinematics.FlowFromStage(
        StageAngles{s.pitch.position_deg, s.yaw.position_deg});
    EXPECT_DOUBLE_EQ(s.flow.alpha_rad, flow.alpha_rad);
    EXPECT_DOUBLE_EQ(s.flow.beta_rad, flow.beta_rad);
  }
  EXPECT_GT(pitch_moving, 10u);
  EXPECT_GT(yaw_moving, 10u);
  // Without an observer nothing is called.
  rig.traverse->SetMotionObserver({});
  const std::size_t before = seen.size();
  ASSERT_TRUE(rig.traverse->MoveToStage({0.0, 0.0}));
  EXPECT_EQ(seen.size(), before);
}

TEST(AxisConfig, Validation) {
  AxisConfig a;
  EXPECT_TRUE(a.Validate());
  a.steps_per_degree = 0.0;
  EXPECT_FALSE(a.Validate());
  a = AxisConfig{};
  a.min_deg = 5.0;
  a.max_deg = 5.0;
  EXPECT_FALSE(a.Validate());
  TraverseConfig c = Config();
  c.yaw.motor = 1;
  EXPECT_FALSE(c.Validate());
}

}  // namespace
}  // namespace probecal::traverse
