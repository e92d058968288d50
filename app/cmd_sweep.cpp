// probecal sweep: run a calibration sweep of a probe on a rig and store every point in the probe
// library as it is measured; --resume ID continues an interrupted sweep (after a crash, a power
// loss or an abort) with its stored plan, rig and conditions. --simulated runs the in-process
// simulated rig in virtual time (ports of the rig configuration replaced), deterministic with
// --seed; --preview prints points, duration and travel without moving anything.
#include <QCommandLineParser>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <future>
#include <optional>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "commands.hpp"
#include "probecal/calibration/sweep_runner.hpp"
#include "probecal/calibration/sweep_setup.hpp"
#include "probecal/traverse/simulated_rig.hpp"
#include "store_support.hpp"
#include "sweep_lock.hpp"

namespace probecal::app {
namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void OnInterrupt(int /*signal*/) { g_interrupted = true; }

using calibration::SweepSetup;

void PrintPreview(const calibration::SweepPreview& p) {
  std::printf("points %d (grid %d, reference re-visits %d, validation %d)\n", p.points,
              p.grid_points, p.reference_points, p.validation_points);
  std::printf("travel pitch %.0f deg, yaw %.0f deg\n", p.pitch_travel_deg, p.yaw_travel_deg);
  std::printf("estimated duration %.0f s (%.1f h)\n", p.estimated_s, p.estimated_s / 3600.0);
}

}  // namespace

int RunSweep(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral(
      "Run a calibration sweep and store every point; --resume ID continues an interrupted one."));
  parser.addOption(
      {QStringLiteral("rig"), QStringLiteral("Rig configuration."), QStringLiteral("RIG.json")});
  parser.addOption(
      {QStringLiteral("plan"), QStringLiteral("Sweep plan."), QStringLiteral("PLAN.json")});
  parser.addOption({QStringLiteral("probe"), QStringLiteral("Probe name in the library."),
                    QStringLiteral("NAME")});
  parser.addOption(
      {QStringLiteral("resume"), QStringLiteral("Continue this sweep."), QStringLiteral("ID")});
  parser.addOption({QStringLiteral("simulated"),
                    QStringLiteral("Use the in-process simulated rig (virtual time).")});
  parser.addOption({QStringLiteral("seed"), QStringLiteral("Simulator seed (1)."),
                    QStringLiteral("N"), QStringLiteral("1")});
  parser.addOption({QStringLiteral("sim-probe"),
                    QStringLiteral("Simulate this probe (Aeroprobe PCF) instead of a hemisphere."),
                    QStringLiteral("PCF")});
  parser.addOption({QStringLiteral("preview"),
                    QStringLiteral("Print points, duration and travel; move nothing.")});
  parser.addOption({QStringLiteral("assume-ready"),
                    QStringLiteral("Do not ask the operator to cover/uncover the probe.")});
  parser.addOption({QStringLiteral("json"), QStringLiteral("Print a JSON summary.")});
  parser.addOption({QStringLiteral("events"),
                    QStringLiteral("Print one JSON line per progress event on stdout.")});
  parser.addOption(
      {QStringLiteral("progress"), QStringLiteral("Progress line even without a tty.")});
  AddDbOption(parser);
  int code = 0;
  if (!ParseOrExplain(parser, arguments, code)) return code;

  const bool resume = parser.isSet(QStringLiteral("resume"));
  SweepSetup setup;
  if (!resume) {
    for (const char* o : {"rig", "plan", "probe"}) {
      if (!parser.isSet(QString::fromLatin1(o))) {
        return FailUsage("sweep", QStringLiteral("--%1 is required (or --resume ID)").arg(o));
      }
    }
    auto rig = traverse::ReadRigConfig(parser.value(QStringLiteral("rig")).toStdString());
    if (!rig) return Fail("sweep", rig.error());
    auto plan = calibration::ReadSweepPlan(parser.value(QStringLiteral("plan")).toStdString());
    if (!plan) return Fail("sweep", plan.error());
    setup.rig = *rig;
    setup.plan = *plan;
    setup.simulated = parser.isSet(QStringLiteral("simulated"));
    bool ok = false;
    setup.seed = parser.value(QStringLiteral("seed")).toULongLong(&ok);
    if (!ok) return FailUsage("sweep", QStringLiteral("--seed must be a whole number"));
    setup.sim_probe = parser.value(QStringLiteral("sim-probe")).toStdString();
  }
  auto points_for = [](const SweepSetup& s) {
    return calibration::ExpandPlanForRig(s.plan, s.rig.traverse.axes);
  };
  if (!resume && parser.isSet(QStringLiteral("preview"))) {
    auto points = points_for(setup);
    if (!points) return Fail("sweep", points.error());
    const auto& a = setup.rig.traverse.axes;
    PrintPreview(calibration::Preview(setup.plan, *points,
                                      {a.pitch.speed_deg_s, a.pitch.accel_deg_s2},
                                      {a.yaw.speed_deg_s, a.yaw.accel_deg_s2}));
    return kExitOk;
  }

  // The plan is checked against the rig before a library is opened or created.
  if (!resume) {
    auto points = points_for(setup);
    if (!points) return Fail("sweep", points.error());
  }
  auto store = OpenStore(parser, resume ? calibration::ProbeStore::Access::kExisting
                                        : calibration::ProbeStore::Access::kCreate);
  if (!store) return Fail("sweep", store.error());
  calibration::SweepRecord record;
  std::optional<SweepLock> lock;  // held while this process runs the sweep
  if (resume) {
    bool ok = false;
    const qlonglong id = parser.value(QStringLiteral("resume")).toLongLong(&ok);
    if (!ok) return FailUsage("sweep", QStringLiteral("--resume needs a sweep id"));
    auto r = store->GetSweep(id);
    if (!r) return Fail("sweep", r.error());
    auto locked = SweepLock::Take(store->path(), id);
    if (!locked) return Fail("sweep", locked.error());
    lock.emplace(std::move(*locked));
    if (r->status == calibration::SweepStatus::kComplete) {
      const std::string what = "sweep " + std::to_string(id) + " is complete; nothing to resume";
      return Fail("sweep", MakeError(ErrorCode::kInvalidArgument, what).error());
    }
    record = *r;
    auto s = calibration::SweepSetupFromRecord(record);
    if (!s) return Fail("sweep", s.error());
    setup = *s;
  }
  auto points = points_for(setup);
  if (!points) return Fail("sweep", points.error());
  if (!resume) {
    auto created = calibration::CreateSweepRecord(
        *store, setup, parser.value(QStringLiteral("probe")).toStdString(),
        static_cast<int>(points->size()));
    if (!created) {
      const bool usage = created.error().code == ErrorCode::kInvalidArgument;
      return Fail("sweep", created.error(), usage ? kExitBadInput : kExitFailure);
    }
    record = *created;
    auto locked = SweepLock::Take(store->path(), record.id);
    if (!locked) return Fail("sweep", locked.error());
    lock.emplace(std::move(*locked));
  }
  const bool json = parser.isSet(QStringLiteral("json"));
  // With --events (or --json) stdout carries JSON only; the plain lines go to stderr.
  FILE* text = json || parser.isSet(QStringLiteral("events")) ? stderr : stdout;
  std::fprintf(text, "sweep %lld: %d points%s\n", static_cast<long long>(record.id),
               record.planned_points, resume ? " (resuming)" : "");
  if (parser.isSet(QStringLiteral("events"))) {  // the first event: which sweep this is
    std::printf("%s\n", nlohmann::json{{"event", "sweep"},
                                       {"sweep_id", record.id},
                                       {"points", record.planned_points},
                                       {"resuming", resume}}
                            .dump()
                            .c_str());
    std::fflush(stdout);
  }
  std::fflush(json ? stderr : stdout);

  // The rig: the simulator in virtual time, or the hardware on the steady clock.
  std::shared_ptr<Clock> clock;
  std::unique_ptr<traverse::SimulatedRig> sim;
  traverse::RigConfig effective = setup.rig;
  if (setup.simulated) {
    clock = std::make_shared<VirtualClock>();
    auto started = calibration::StartSimulatedRig(setup, clock);
    if (!started) {
      const bool usage = started.error().code != ErrorCode::kIo;
      return Fail("sweep", started.error(), usage ? kExitBadInput : kExitFailure);
    }
    sim = std::move(*started);
    effective = sim->config();
  } else {
    clock = std::make_shared<SteadyClock>();
  }
  auto rig = traverse::OpenRig(effective, clock);
  if (!rig) return Fail("sweep", rig.error(), kExitFailure);

  calibration::SweepHooks hooks;
  const bool ask = !setup.simulated && !parser.isSet(QStringLiteral("assume-ready"));
  hooks.operator_request = [&](calibration::OperatorRequest r) -> Status {
    const bool cover = r == calibration::OperatorRequest::kCoverProbe;
    if (sim) {
      sim->SetFlow(!cover);
      return {};
    }
    if (!ask) return {};
    std::fprintf(stderr, "\n%s, then press Enter: ",
                 cover ? "Cover the probe (tunnel off)" : "Uncover the probe, start the tunnel");
    std::fflush(stderr);
    if (std::fgetc(stdin) == EOF) return MakeError(ErrorCode::kCancelled, "no operator answer");
    return {};
  };
  if (sim)
    hooks.begin_point = [&](int index) { sim->BeginPoint(static_cast<std::uint64_t>(index)); };
  const ProgressCallback progress = StderrProgress(parser.isSet(QStringLiteral("progress")));
  const bool events = parser.isSet(QStringLiteral("events"));
  hooks.on_event = [&](const calibration::SweepEvent& e) {
    if (events) {
      static constexpr const char* kKinds[] = {"stage", "point", "paused", "resumed"};
      nlohmann::json line = {{"event", kKinds[static_cast<int>(e.kind)]},
                             {"stage", e.stage},
                             {"done", e.done},
                             {"total", e.total},
                             {"eta_s", e.eta_s}};
      if (e.point != nullptr) {
        line["index"] = e.point->index;
        line["alpha_deg"] = e.point->alpha_deg;
        line["beta_deg"] = e.point->beta_deg;
        line["q_pa"] = e.point->tunnel.dynamic_pa;
      }
      std::printf("%s\n", line.dump().c_str());
      std::fflush(stdout);
    }
    if (!progress) return;
    const double f = e.total > 0 ? static_cast<double>(e.done) / e.total : 0.0;
    std::string stage = e.stage;
    if (e.eta_s > 0.0) stage += "  rig ETA " + std::to_string(std::lround(e.eta_s)) + " s";
    progress(f, stage);
  };

  // Crash tests: PROBECAL_CRASH_IN_COMMIT=N kills this process inside the N-th point commit of
  // this run, after the point's rows are written and before the transaction commits.
  if (const char* n = std::getenv("PROBECAL_CRASH_IN_COMMIT"); n != nullptr && *n != '\0') {
    store->SetBeforeCommitHook([left = std::atoi(n)]() mutable {
      if (--left == 0) std::raise(SIGKILL);
    });
  }
  calibration::SweepControl control;
  calibration::SweepRunOptions options;
  std::signal(SIGINT, OnInterrupt);
  std::signal(SIGTERM, OnInterrupt);
  // The sweep runs on a worker thread; this thread only watches for an interrupt.
  auto done = std::async(std::launch::async, [&] {
    return calibration::RunSweep(*rig, setup.plan, *points, *store, record.id, *clock, options,
                                 hooks, control);
  });
  while (done.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
    if (g_interrupted) control.Abort();
  }
  const calibration::SweepRunSummary summary = done.get();
  if (progress) std::fputs("\n", stderr);
  if (json) {
    std::printf("%s\n", nlohmann::json{{"sweep_id", record.id},
                                       {"status", std::string(ToString(summary.status))},
                                       {"planned", summary.planned},
                                       {"committed", summary.committed},
                                       {"skipped", summary.skipped},
                                       {"elapsed_s", summary.elapsed_s},
                                       {"message", summary.message}}
                            .dump()
                            .c_str());
  } else {
    std::fprintf(text,
                 "sweep %lld %s: %d points measured, %d already stored, %.0f s on the rig clock\n",
                 static_cast<long long>(record.id), std::string(ToString(summary.status)).c_str(),
                 summary.committed, summary.skipped, summary.elapsed_s);
    if (!summary.message.empty()) std::fprintf(text, "  %s\n", summary.message.c_str());
  }
  if (summary.status != calibration::SweepStatus::kComplete) {
    std::fprintf(stderr, "probecal sweep: %s; resume with: probecal sweep --resume %lld\n",
                 summary.message.c_str(), static_cast<long long>(record.id));
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace probecal::app
