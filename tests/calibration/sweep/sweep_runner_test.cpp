// The sweep runner on the simulated rig in virtual time with a real SQLite store (issue #4):
// a complete sweep, pause/resume from another thread, abort and resume, a fault in the middle
// (rig stopped, points kept, resumable), and a resumed sweep measuring exactly what an
// uninterrupted one measures (the basis of the crash-safety acceptance test).
#include "probecal/calibration/sweep_runner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <future>
#include <thread>

#include "probecal/core/units.hpp"
#include "probecal/traverse/simulated_rig.hpp"

namespace probecal::calibration {
namespace {

namespace fs = std::filesystem;

SweepPlan SmallPlan() {
  SweepPlan p;
  p.grid.pitch = {-10.0, 10.0, 5.0};
  p.grid.yaw = {-10.0, 10.0, 10.0};
  p.settle.time_s = 0.5;
  p.dwell.time_s = 1.0;
  p.reference_every = 6;
  SweepGrid v;
  v.pitch = {-7.5, 7.5, 15.0};
  v.yaw = {0.0, 0.0, 1.0};
  p.validation = v;
  p.zero.time_s = 1.0;
  p.tunnel.reading_s = 0.5;
  return p;
}

class SweepRunnerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("probecal-sweep-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A store with probe Kirk and one planned sweep of `plan`.
  struct Bench {
    ProbeStore store;
    std::int64_t sweep_id = 0;
    std::vector<PlannedPoint> points;
  };
  Bench MakeBench(const std::string& db, const SweepPlan& plan) {
    auto store = ProbeStore::Open(dir_ / db);
    EXPECT_TRUE(store) << store.error().ToString();
    ProbeRecord kirk;
    kirk.name = "Kirk";
    auto probe = store->AddProbe(kirk);
    EXPECT_TRUE(probe) << probe.error().ToString();
    auto points = ExpandPlan(plan, rig_config_.traverse.axes.kinematics);
    EXPECT_TRUE(points);
    SweepRecord r;
    r.probe_id = probe->id;
    r.plan_json = WriteSweepPlan(plan);
    r.conditions_json = "{}";
    r.source = "simulated rig";
    r.planned_points = static_cast<int>(points->size());
    auto sweep = store->CreateSweep(r);
    EXPECT_TRUE(sweep) << sweep.error().ToString();
    return Bench{std::move(*store), sweep->id, *points};
  }

  // One "process": a fresh simulator, clock and rig, then RunSweep.
  SweepRunSummary Run(Bench& b, const SweepPlan& plan, SweepControl& control,
                      std::function<void(const SweepEvent&)> on_event = {},
                      std::function<void(traverse::SimulatedRig&)> before = {}) {
    auto clock = std::make_shared<VirtualClock>();
    traverse::SimulatedRigOptions o;
    o.rig = rig_config_;
    o.tunnel.seed = 42;
    auto sim = traverse::SimulatedRig::Start(o, clock);
    EXPECT_TRUE(sim) << sim.error().ToString();
    if (before) before(**sim);
    auto rig = traverse::OpenRig((*sim)->config(), clock);
    EXPECT_TRUE(rig) << rig.error().ToString();
    SweepHooks hooks;
    traverse::SimulatedRig* s = sim->get();
    hooks.operator_request = [s](OperatorRequest r) -> Status {
      s->SetFlow(r != OperatorRequest::kCoverProbe);
      return {};
    };
    hooks.begin_point = [s](int index) { s->BeginPoint(static_cast<std::uint64_t>(index)); };
    hooks.on_event = std::move(on_event);
    SweepRunOptions options;
    last_sim_config_ = (*sim)->config();
    return RunSweep(*rig, plan, b.points, b.store, b.sweep_id, *clock, options, hooks, control);
  }

  fs::path dir_;
  traverse::RigConfig rig_config_ = traverse::DefaultSimulatedRigConfig(
      traverse::ControllerKind::kVxm, traverse::ScannerKind::kDsa3217);
  traverse::RigConfig last_sim_config_;
};

TEST_F(SweepRunnerTest, CompleteSweepStoresEveryPointWithItsFlowAngles) {
  const SweepPlan plan = SmallPlan();
  Bench b = MakeBench("a.db", plan);
  SweepControl control;
  std::vector<int> progress;
  const SweepRunSummary s = Run(b, plan, control, [&](const SweepEvent& e) {
    if (e.kind == SweepEvent::Kind::kPoint) progress.push_back(e.done);
  });
  ASSERT_EQ(s.status, SweepStatus::kComplete) << s.message;
  EXPECT_EQ(s.committed, static_cast<int>(b.points.size()));
  EXPECT_EQ(progress.size(), b.points.size());
  auto points = b.store.LoadPoints(b.sweep_id);
  ASSERT_TRUE(points);
  ASSERT_EQ(points->size(), b.points.size());
  const traverse::TraverseKinematics& kin = rig_config_.traverse.axes.kinematics;
  const double step = 1.0 / rig_config_.traverse.axes.pitch.steps_per_degree;
  for (std::size_t i = 0; i < points->size(); ++i) {
    const SweepPoint& p = (*points)[i];
    EXPECT_EQ(p.index, static_cast<int>(i));
    EXPECT_NEAR(p.measured_pitch_deg, b.points[i].pitch_deg, step);
    EXPECT_NEAR(p.measured_yaw_deg, b.points[i].yaw_deg, step);
    const FlowAngles f = kin.FlowFromStage({p.measured_pitch_deg, p.measured_yaw_deg});
    EXPECT_NEAR(p.alpha_deg, units::RadToDeg(f.alpha_rad), 1e-9);
    EXPECT_NEAR(p.beta_deg, units::RadToDeg(f.beta_rad), 1e-9);
    // Zero-corrected q near the simulated 600 Pa (drift 0.5 %), 100 samples at 100 Hz.
    EXPECT_NEAR(p.tunnel.dynamic_pa, 600.0, 6.0);
    EXPECT_EQ(p.channels[0].n + p.channels[0].rejected, 100);
    EXPECT_GT(p.tunnel.density_kg_m3, 1.1);
  }
  auto zeros = b.store.LoadZeros(b.sweep_id);
  ASSERT_TRUE(zeros);
  ASSERT_EQ(zeros->size(), 1U);
  // The simulated offsets are +-1.5 Pa; the zero reading measured them.
  EXPECT_NEAR(zeros->front().offsets[0].mean, 1.5 * std::sin(1.7), 0.1);
  auto record = b.store.GetSweep(b.sweep_id);
  ASSERT_TRUE(record);
  EXPECT_EQ(record->status, SweepStatus::kComplete);
}

TEST_F(SweepRunnerTest, PauseAndResumeFromAnotherThread) {
  const SweepPlan plan = SmallPlan();
  Bench b = MakeBench("a.db", plan);
  SweepControl control;
  std::promise<void> paused;
  bool once = false;
  auto future = std::async(std::launch::async, [&] {
    return Run(b, plan, control, [&](const SweepEvent& e) {
      if (e.kind == SweepEvent::Kind::kPoint && e.done == 3 && !once) {
        once = true;
        control.Pause();
      }
      if (e.kind == SweepEvent::Kind::kPaused) paused.set_value();
    });
  });
  auto paused_future = paused.get_future();
  while (paused_future.wait_for(std::chrono::milliseconds(10)) != std::future_status::ready) {
    ASSERT_NE(future.wait_for(std::chrono::seconds(0)), std::future_status::ready)
        << "the sweep ended without pausing: " << future.get().message;
  }
  EXPECT_EQ(b.store.CommittedIndices(b.sweep_id).value_or(std::vector<int>{}).size(), 0U + 3U);
  control.Resume();
  ASSERT_EQ(future.wait_for(std::chrono::seconds(60)), std::future_status::ready);
  const SweepRunSummary s = future.get();
  EXPECT_EQ(s.status, SweepStatus::kComplete) << s.message;
}

// Abort after some points, resume in a new "process": the resumed sweep skips the stored points
// and measures the others exactly as an uninterrupted sweep with the same seed does.
TEST_F(SweepRunnerTest, AbortedAndResumedSweepEqualsAnUninterruptedOne) {
  const SweepPlan plan = SmallPlan();
  Bench whole = MakeBench("whole.db", plan);
  SweepControl c1;
  ASSERT_EQ(Run(whole, plan, c1).status, SweepStatus::kComplete);

  Bench parts = MakeBench("parts.db", plan);
  SweepControl c2;
  const SweepRunSummary first = Run(parts, plan, c2, [&](const SweepEvent& e) {
    if (e.kind == SweepEvent::Kind::kPoint && e.done == 7) c2.Abort();
  });
  EXPECT_EQ(first.status, SweepStatus::kAborted);
  EXPECT_EQ(first.committed, 7);
  SweepControl c3;
  const SweepRunSummary second = Run(parts, plan, c3);
  ASSERT_EQ(second.status, SweepStatus::kComplete) << second.message;
  EXPECT_EQ(second.skipped, 7);
  EXPECT_EQ(second.committed, static_cast<int>(parts.points.size()) - 7);

  auto a = whole.store.LoadPoints(whole.sweep_id);
  auto p = parts.store.LoadPoints(parts.sweep_id);
  ASSERT_TRUE(a && p);
  ASSERT_EQ(a->size(), p->size());
  double worst = 0.0;
  for (std::size_t i = 0; i < a->size(); ++i) {
    for (int r = 0; r < 8; ++r) {
      const double x = (*a)[i].channels[r].mean, y = (*p)[i].channels[r].mean;
      if (std::isnan(x) && std::isnan(y)) continue;
      worst = std::max(worst, std::abs(x - y));
      if (std::abs(x - y) > 1e-3 && r == 0) {
        auto ra = whole.store.LoadRawSamples(whole.sweep_id, static_cast<int>(i));
        auto rb = parts.store.LoadRawSamples(parts.sweep_id, static_cast<int>(i));
        ADD_FAILURE() << "point " << i << " role " << r << ": " << x << " vs " << y << " frames "
                      << ra->first_frame << "+" << ra->frames() << " vs " << rb->first_frame << "+"
                      << rb->frames() << " started " << (*a)[i].started_ns << " vs "
                      << (*p)[i].started_ns << " first " << ra->pa[0][0] << " vs " << rb->pa[0][0]
                      << " n " << (*a)[i].channels[0].n << " " << (*p)[i].channels[0].n;
      }
    }
  }
  // Not bit-for-bit only through the tube lag carried from before the re-visit (e^-10 of it).
  EXPECT_LT(worst, 1e-3) << "largest difference of a channel mean, Pa";
  RecordProperty("largest_difference_pa", std::to_string(worst));
}

TEST_F(SweepRunnerTest, FaultStopsTheRigKeepsThePointsAndResumes) {
  const SweepPlan plan = SmallPlan();
  Bench b = MakeBench("a.db", plan);
  SweepControl control;
  traverse::SimulatedRig* sim = nullptr;
  const SweepRunSummary s = Run(
      b, plan, control,
      [&](const SweepEvent& e) {
        if (e.kind == SweepEvent::Kind::kPoint && e.done == 4) {
          sim->InjectFault(traverse::RigFault::kStall, 1);
        }
      },
      [&](traverse::SimulatedRig& r) { sim = &r; });
  EXPECT_EQ(s.status, SweepStatus::kFailed);
  EXPECT_NE(s.message.find(last_sim_config_.traverse.port), std::string::npos) << s.message;
  EXPECT_GE(s.committed, 4);
  auto record = b.store.GetSweep(b.sweep_id);
  ASSERT_TRUE(record);
  EXPECT_EQ(record->status, SweepStatus::kFailed);
  EXPECT_EQ(record->status_message, s.message);
  SweepControl again;
  const SweepRunSummary resumed = Run(b, plan, again);
  ASSERT_EQ(resumed.status, SweepStatus::kComplete) << resumed.message;
  EXPECT_EQ(resumed.skipped + resumed.committed, static_cast<int>(b.points.size()));
}

}  // namespace
}  // namespace probecal::calibration
