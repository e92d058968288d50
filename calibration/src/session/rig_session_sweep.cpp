// RigSession: the sweep job, its pause and resume.
#include "probecal/calibration/rig_session.hpp"

#include "probecal/traverse/rig.hpp"

namespace probecal::calibration {

Result<std::int64_t> RigSession::StartSweep(SweepRequest request) {
  auto opened = ProbeStore::Open(request.store);
  if (!opened) return std::unexpected(opened.error());
  auto store = std::make_shared<ProbeStore>(std::move(*opened));
  SweepSetup setup;
  SweepRecord record;
  if (request.resume_id) {
    auto r = store->GetSweep(*request.resume_id);
    if (!r) return std::unexpected(r.error());
    const std::string what = "sweep " + std::to_string(r->id);
    if (r->status == SweepStatus::kComplete) {
      return MakeError(ErrorCode::kInvalidArgument, what + " is complete; nothing to resume");
    }
    auto s = SweepSetupFromRecord(*r);
    if (!s) return std::unexpected(s.error());
    if (s->simulated != simulated()) {
      return MakeError(ErrorCode::kInvalidArgument,
                       what + " was measured on the " +
                           (s->simulated ? "simulated rig" : "real rig") +
                           "; open that rig to resume it");
    }
    setup = *s;
    record = *r;
  } else {
    setup.plan = request.plan;
    setup.rig = options_.rig;
    setup.simulated = simulated();
    setup.seed = options_.seed;
    setup.sim_probe = options_.sim_probe;
    setup.sim_q_pa = options_.sim_q_pa;
  }
  auto points = ExpandPlanForRig(setup.plan, setup.rig.traverse.axes);
  if (!points) return std::unexpected(points.error());
  if (!request.resume_id) {
    auto created =
        CreateSweepRecord(*store, setup, request.probe_name, static_cast<int>(points->size()));
    if (!created) return std::unexpected(created.error());
    record = *created;
  }
  auto control = std::make_shared<SweepControl>();
  {
    std::lock_guard lock(sweep_mutex_);
    sweep_control_ = control;
  }
  Post("sweep",
       [this, store, setup, points = std::move(*points), record, control,
        request = std::move(request)](std::stop_token stop) -> Status {
         std::stop_callback abort_on_stop(stop, [&control] { control->Abort(); });
         SweepHooks hooks;
         hooks.operator_request = [this, &request](OperatorRequest r) -> Status {
           if (sim_) {
             sim_->SetFlow(r != OperatorRequest::kCoverProbe);
             return {};
           }
           return request.operator_request ? request.operator_request(r) : Status{};
         };
         if (sim_)
           hooks.begin_point = [this](int i) { sim_->BeginPoint(static_cast<std::uint64_t>(i)); };
         hooks.on_event = callbacks_.on_sweep_event;
         hooks.on_samples = callbacks_.on_samples;
         const SweepRunSummary summary = RunSweep(*rig_, setup.plan, points, *store, record.id,
                                                  *clock_, request.options, hooks, *control);
         connected_ = true;  // the runner connected the rig itself
         {
           std::lock_guard lock(sweep_mutex_);
           sweep_control_.reset();
         }
         if (callbacks_.on_sweep_finished) callbacks_.on_sweep_finished(record.id, summary);
         if (summary.status == SweepStatus::kComplete) return {};
         return MakeError(
             summary.status == SweepStatus::kAborted ? ErrorCode::kCancelled : ErrorCode::kIo,
             "sweep " + std::to_string(record.id) + " " + std::string(ToString(summary.status)) +
                 ": " + summary.message);
       });
  return record.id;
}

void RigSession::PauseSweep() {
  std::lock_guard lock(sweep_mutex_);
  if (sweep_control_) sweep_control_->Pause();
}

void RigSession::ResumeSweep() {
  std::lock_guard lock(sweep_mutex_);
  if (sweep_control_) sweep_control_->Resume();
}

}  // namespace probecal::calibration
