#include "dwell_comparison.hpp"

#include "probecal/calibration/fit.hpp"
#include "probecal/calibration/replay_probe.hpp"
#include "probecal/calibration/sweep_fit_data.hpp"
#include "probecal/calibration/sweep_runner.hpp"
#include "probecal/traverse/simulated_rig.hpp"

namespace probecal::calibration {
namespace {

Result<DwellRun> RunOne(const DwellSetup& setup, const SettlePolicy& settle,
                        const DwellPolicy& dwell, const std::filesystem::path& db) {
  SweepPlan plan;
  plan.grid.pitch = setup.pitch;
  plan.grid.yaw = setup.yaw;
  plan.settle = settle;
  plan.dwell = dwell;
  SweepGrid validation;
  validation.pitch = {setup.pitch.from_deg + 0.5 * setup.pitch.step_deg,
                      setup.pitch.to_deg - 0.5 * setup.pitch.step_deg, 2.0 * setup.pitch.step_deg};
  validation.yaw = {setup.yaw.from_deg + 0.5 * setup.yaw.step_deg,
                    setup.yaw.to_deg - 0.5 * setup.yaw.step_deg, 2.0 * setup.yaw.step_deg};
  plan.validation = validation;
  plan.zero.time_s = 2.0;

  std::filesystem::remove(db);
  auto store = ProbeStore::Open(db);
  if (!store) return std::unexpected(store.error());
  ProbeRecord probe;
  probe.name = "Kirk";
  auto added = store->AddProbe(probe);
  if (!added) return std::unexpected(added.error());
  auto clock = std::make_shared<VirtualClock>();
  traverse::SimulatedRigOptions o;
  o.rig = traverse::DefaultSimulatedRigConfig(traverse::ControllerKind::kVxm,
                                              traverse::ScannerKind::kDsa3217);
  o.rig.scanner.rate_hz = setup.rate_hz;
  o.rig.scanner.block_frames = static_cast<std::size_t>(setup.block_frames);
  o.tunnel.seed = setup.seed;
  o.tunnel.noise_pa = setup.noise_pa;
  o.tunnel.turbulence_fraction = setup.turbulence_fraction;
  o.tunnel.lag_time_constant_s = setup.lag_s;
  if (!setup.probe_pcf.empty()) {
    auto replay = ReplayProbeFromPcf(setup.probe_pcf);
    if (!replay) return std::unexpected(replay.error());
    o.probe = *replay;
  }
  auto points = ExpandPlan(plan, o.rig.traverse.axes.kinematics);
  if (!points) return std::unexpected(points.error());
  SweepRecord record;
  record.probe_id = added->id;
  record.plan_json = WriteSweepPlan(plan);
  record.conditions_json = "{}";
  record.source = "simulated rig";
  record.planned_points = static_cast<int>(points->size());
  auto sweep = store->CreateSweep(record);
  if (!sweep) return std::unexpected(sweep.error());
  auto sim = traverse::SimulatedRig::Start(o, clock);
  if (!sim) return std::unexpected(sim.error());
  auto rig = traverse::OpenRig((*sim)->config(), clock);
  if (!rig) return std::unexpected(rig.error());
  SweepHooks hooks;
  traverse::SimulatedRig* s = sim->get();
  hooks.operator_request = [s](OperatorRequest r) -> Status {
    s->SetFlow(r != OperatorRequest::kCoverProbe);
    return {};
  };
  hooks.begin_point = [s](int index) { s->BeginPoint(static_cast<std::uint64_t>(index)); };
  SweepControl control;
  SweepRunOptions options;
  options.keep_raw_samples = false;
  const SweepRunSummary summary =
      RunSweep(*rig, plan, *points, *store, sweep->id, *clock, options, hooks, control);
  if (summary.status != SweepStatus::kComplete) {
    return MakeError(ErrorCode::kIo, "sweep failed: " + summary.message);
  }
  auto stored = store->LoadPoints(sweep->id);
  if (!stored) return std::unexpected(stored.error());
  DwellRun run;
  run.sweep_s = summary.elapsed_s;
  run.points = static_cast<int>(stored->size());
  for (const SweepPoint& p : *stored) {
    run.dwell_s += p.dwell_s;
    run.settle_s += p.settle_s;
  }
  ProbeDescription description;
  description.serial = "Kirk";
  const SpeedData speed = SpeedDataFromSweep(*stored, description.ports, "sweep");
  FitOptions fit_options;
  // Issue #4 compared the dwell policies with polynomial surfaces; kept so (with auto's local
  // surfaces on this 49-point grid the adaptive dwell's beta is 12 % worse, not 10 %).
  fit_options.method = SurfaceMethod::kPolynomial;
  auto fit = FitProbeCalibration(description, {speed}, fit_options);
  if (!fit) return std::unexpected(fit.error());
  run.alpha_rmse_deg = fit->validation.alpha_deg.rmse;
  run.beta_rmse_deg = fit->validation.beta_deg.rmse;
  return run;
}

}  // namespace

Result<DwellComparison> CompareDwellPolicies(const DwellSetup& setup,
                                             const std::filesystem::path& folder) {
  DwellPolicy fixed;
  fixed.mode = DwellPolicy::Mode::kFixed;
  fixed.time_s = 5.0;
  DwellPolicy adaptive = setup.adaptive;
  adaptive.mode = DwellPolicy::Mode::kAdaptive;
  auto a = RunOne(setup, setup.fixed_settle, fixed, folder / "fixed.db");
  if (!a) return std::unexpected(a.error());
  auto b = RunOne(setup, setup.adaptive_settle, adaptive, folder / "adaptive.db");
  if (!b) return std::unexpected(b.error());
  return DwellComparison{*a, *b};
}

}  // namespace probecal::calibration
