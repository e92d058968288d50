// RigSession on the simulated rig, without Qt: jobs on the device thread, and (issue #8) the
// snapshots a move publishes while it runs, so the Rig panel shows the stage travelling.
#include "probecal/calibration/rig_session.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <mutex>
#include <string>
#include <vector>

#include "probecal/traverse/simulated_rig.hpp"

namespace probecal::calibration {
namespace {

struct Recorder {
  std::mutex mutex;
  std::vector<RigSnapshot> snapshots;
  std::vector<std::pair<std::string, Status>> jobs;
  std::vector<std::size_t> sample_frames;

  RigSessionCallbacks Callbacks() {
    RigSessionCallbacks c;
    c.on_status = [this](const RigSnapshot& s) {
      std::lock_guard lock(mutex);
      snapshots.push_back(s);
    };
    c.on_job_done = [this](const std::string& job, const Status& outcome) {
      std::lock_guard lock(mutex);
      jobs.emplace_back(job, outcome);
    };
    c.on_samples = [this](const traverse::RigSamples& s) {
      std::lock_guard lock(mutex);
      sample_frames.push_back(s.size());
    };
    return c;
  }
};

RigSessionOptions Simulated() {
  RigSessionOptions o;
  o.simulated = true;
  o.rig = traverse::DefaultSimulatedRigConfig(traverse::ControllerKind::kVxm,
                                              traverse::ScannerKind::kDsa3217);
  o.motion_publish_s = 0.0;  // every poll: the test needs no real-time throttle
  return o;
}

TEST(RigSession, OptionsValidate) {
  RigSessionOptions o = Simulated();
  EXPECT_TRUE(o.Validate());
  o.motion_publish_s = -1.0;
  EXPECT_FALSE(o.Validate());
  o.motion_publish_s = 0.05;
  o.idle_poll_s = 0.0;
  EXPECT_FALSE(o.Validate());
}

// Issue #8: a jog publishes the positions while the stage moves (job "jog", in_motion), the
// jogged axis advancing towards the target; the snapshot after the job has the final position.
TEST(RigSession, JogPublishesPositionsWhileTheStageMoves) {
  Recorder rec;
  auto session = RigSession::Open(Simulated(), rec.Callbacks());
  ASSERT_TRUE(session) << session.error().ToString();
  (*session)->Connect();
  (*session)->Home();
  ASSERT_TRUE((*session)->WaitIdle(std::chrono::seconds(120)));
  double start = 0.0;
  {
    std::lock_guard lock(rec.mutex);
    ASSERT_EQ(rec.jobs.size(), 2u);
    for (const auto& [job, outcome] : rec.jobs) {
      ASSERT_TRUE(outcome) << job;
    }
    ASSERT_FALSE(rec.snapshots.empty());
    // Issue 23: homing is shown as it runs, its positions unknown until both axes are homed.
    std::size_t homing = 0;
    for (const auto& s : rec.snapshots) {
      if (!s.in_motion) continue;
      ++homing;
      EXPECT_EQ(s.job, "home");
      ASSERT_TRUE(s.status.has_value());
      EXPECT_FALSE(s.status->positions_known());
    }
    EXPECT_GT(homing, 5u);
    ASSERT_TRUE(rec.snapshots.back().status.has_value());
    start = rec.snapshots.back().status->pitch.position_deg;
    rec.snapshots.clear();
  }
  (*session)->Jog(StageAxis::kPitch, 10.0);
  ASSERT_TRUE((*session)->WaitIdle(std::chrono::seconds(120)));
  std::lock_guard lock(rec.mutex);
  ASSERT_EQ(rec.jobs.size(), 3u);
  ASSERT_TRUE(rec.jobs.back().second) << rec.jobs.back().second.error().ToString();
  std::vector<double> travel;
  double yaw = 0.0;
  for (const auto& s : rec.snapshots) {
    if (!s.in_motion) continue;
    EXPECT_EQ(s.job, "jog");
    ASSERT_TRUE(s.status.has_value());
    if (travel.empty()) yaw = s.status->yaw.position_deg;
    EXPECT_DOUBLE_EQ(s.status->yaw.position_deg, yaw);  // only pitch moves
    travel.push_back(s.status->pitch.position_deg);
  }
  // 10 deg at the simulated rig's speed, polled every 50 ms of rig time: many snapshots.
  ASSERT_GT(travel.size(), 10u);
  std::size_t between = 0;
  for (std::size_t i = 0; i < travel.size(); ++i) {
    if (i > 0) {
      EXPECT_GE(travel[i], travel[i - 1]);
    }
    if (travel[i] > start + 0.5 && travel[i] < start + 9.5) ++between;
  }
  EXPECT_GT(between, 5u);
  // The last snapshot (after the job) is idle and stands at the target.
  const RigSnapshot& last = rec.snapshots.back();
  EXPECT_FALSE(last.in_motion);
  EXPECT_TRUE(last.job.empty());
  ASSERT_TRUE(last.status.has_value());
  EXPECT_NEAR(last.status->pitch.position_deg, start + 10.0, 0.2);
}

// Issue 23: Sample reads the scanner at the stage as it stands and passes the samples on; a
// duration outside 0.1-60 s is refused with nothing read.
TEST(RigSession, SampleReadsTheScannerAndRefusesABadDuration) {
  Recorder rec;
  auto session = RigSession::Open(Simulated(), rec.Callbacks());
  ASSERT_TRUE(session) << session.error().ToString();
  (*session)->Connect();
  for (const double bad : {0.0, -1.0, 61.0, std::nan("")}) (*session)->Sample(bad);
  (*session)->Sample(0.5);
  ASSERT_TRUE((*session)->WaitIdle(std::chrono::seconds(60)));
  std::lock_guard lock(rec.mutex);
  ASSERT_EQ(rec.jobs.size(), 6U);
  for (std::size_t i = 1; i <= 4; ++i) {
    EXPECT_EQ(rec.jobs[i].first, "sample");
    ASSERT_FALSE(rec.jobs[i].second);
    EXPECT_NE(rec.jobs[i].second.error().message.find("0.1-60 s"), std::string::npos);
  }
  ASSERT_TRUE(rec.jobs[5].second) << rec.jobs[5].second.error().ToString();
  ASSERT_EQ(rec.sample_frames.size(), 1U);
  const double rate = (*session)->config().scanner.rate_hz;
  EXPECT_NEAR(static_cast<double>(rec.sample_frames[0]), 0.5 * rate, 1.0);
}

// Issue 23: the emergency stop pressed at a stage standing still (VXM and GRBL simulators): the
// kill reaches the controller (job "emergency stop"), both axes read unhomed with no position,
// every move is refused with the latch as its reason, after release with the missing reference
// run, and after a new Home the stage moves again.
class RigSessionEstop : public ::testing::TestWithParam<traverse::ControllerKind> {};

TEST_P(RigSessionEstop, PressedAtStandstillKillsUnhomesAndRefusesUntilHomed) {
  Recorder rec;
  RigSessionOptions o = Simulated();
  o.rig = traverse::DefaultSimulatedRigConfig(GetParam(), traverse::ScannerKind::kDsa3217);
  auto session = RigSession::Open(o, rec.Callbacks());
  ASSERT_TRUE(session) << session.error().ToString();
  RigSession& rig = **session;
  rig.Connect();
  rig.Home();
  rig.Jog(StageAxis::kPitch, 5.0);
  ASSERT_TRUE(rig.WaitIdle(std::chrono::seconds(120)));
  const auto last_job = [&] {
    std::lock_guard lock(rec.mutex);
    return rec.jobs.back();
  };
  ASSERT_TRUE(last_job().second);
  rig.EmergencyStop();
  ASSERT_TRUE(rig.WaitIdle(std::chrono::seconds(60)));
  {
    auto [job, outcome] = last_job();
    EXPECT_EQ(job, RigSession::kEmergencyStopJob);
    EXPECT_TRUE(outcome) << outcome.error().ToString();
  }
  rig.Jog(StageAxis::kYaw, 1.0);
  ASSERT_TRUE(rig.WaitIdle(std::chrono::seconds(60)));
  {
    auto [job, outcome] = last_job();
    EXPECT_EQ(job, "jog");
    ASSERT_FALSE(outcome);
    EXPECT_NE(outcome.error().message.find("emergency stop latched"), std::string::npos)
        << outcome.error().message;
  }
  {
    std::lock_guard lock(rec.mutex);
    ASSERT_TRUE(rec.snapshots.back().status.has_value());
    EXPECT_TRUE(rec.snapshots.back().estop_latched);
    EXPECT_FALSE(rec.snapshots.back().status->positions_known());
  }
  rig.ReleaseEmergencyStop();
  rig.Jog(StageAxis::kYaw, 1.0);
  ASSERT_TRUE(rig.WaitIdle(std::chrono::seconds(60)));
  {
    auto [job, outcome] = last_job();
    ASSERT_FALSE(outcome);
    EXPECT_NE(outcome.error().message.find("not homed"), std::string::npos)
        << outcome.error().message;
  }
  rig.Home();
  rig.Jog(StageAxis::kYaw, 1.0);
  ASSERT_TRUE(rig.WaitIdle(std::chrono::seconds(120)));
  {
    auto [job, outcome] = last_job();
    EXPECT_EQ(job, "jog");
    EXPECT_TRUE(outcome) << outcome.error().ToString();
  }
}

INSTANTIATE_TEST_SUITE_P(Controllers, RigSessionEstop,
                         ::testing::Values(traverse::ControllerKind::kVxm,
                                           traverse::ControllerKind::kGrbl),
                         [](const auto& info) {
                           return std::string(traverse::ToString(info.param));
                         });

}  // namespace
}  // namespace probecal::calibration
