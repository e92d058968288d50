// The sweep runner's state machine; see sweep_runner.hpp.
#include "probecal/calibration/sweep_runner.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "probecal/core/units.hpp"

namespace probecal::calibration {

void SweepControl::Pause() {
  std::lock_guard lock(mutex_);
  paused_ = true;
  changed_.notify_all();
}
void SweepControl::Resume() {
  std::lock_guard lock(mutex_);
  paused_ = false;
  changed_.notify_all();
}
void SweepControl::Abort() {
  stop_.request_stop();
  std::lock_guard lock(mutex_);
  changed_.notify_all();
}
bool SweepControl::paused() const {
  std::lock_guard lock(mutex_);
  return paused_;
}
bool SweepControl::aborted() const { return stop_.stop_requested(); }
bool SweepControl::WaitWhilePaused() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return !paused_ || stop_.stop_requested(); });
  return !stop_.stop_requested();
}

namespace {

using traverse::ChannelRole;

Nanoseconds Seconds(double s) {
  return std::chrono::duration_cast<Nanoseconds>(std::chrono::duration<double>(s));
}

class Runner {
 public:
  Runner(traverse::Rig& rig, const SweepPlan& plan, const std::vector<PlannedPoint>& points,
         ProbeStore& store, std::int64_t sweep_id, Clock& clock, const SweepRunOptions& options,
         const SweepHooks& hooks, SweepControl& control)
      : rig_(rig),
        plan_(plan),
        points_(points),
        store_(store),
        id_(sweep_id),
        clock_(clock),
        options_(options),
        hooks_(hooks),
        control_(control) {}

  SweepRunSummary Run() {
    const Nanoseconds start = clock_.Now();
    summary_.planned = static_cast<int>(points_.size());
    Status ok = Body();
    summary_.elapsed_s = ToSeconds(clock_.Now() - start);
    if (ok) {
      summary_.status = SweepStatus::kComplete;
    } else {
      (void)rig_.traverse->Stop();  // best effort: the traverse may be what failed
      summary_.message = ok.error().ToString();
      summary_.status = control_.aborted() || ok.error().code == ErrorCode::kCancelled
                            ? SweepStatus::kAborted
                            : SweepStatus::kFailed;
    }
    (void)store_.SetSweepStatus(id_, summary_.status, summary_.message);
    return summary_;
  }

 private:
  void Emit(SweepEvent::Kind kind, std::string stage, const SweepPoint* point = nullptr) {
    if (!hooks_.on_event) return;
    SweepEvent e;
    e.kind = kind;
    e.stage = std::move(stage);
    e.done = static_cast<int>(done_.size());
    e.total = summary_.planned;
    const int measured = summary_.committed;
    if (measured > 0) {
      e.eta_s = ToSeconds(point_time_) / measured * (e.total - e.done);
    }
    e.point = point;
    hooks_.on_event(e);
  }

  Status Checkpoint() {
    if (control_.paused()) {
      Emit(SweepEvent::Kind::kPaused, "paused");
      if (!control_.WaitWhilePaused()) return MakeError(ErrorCode::kCancelled, "sweep aborted");
      Emit(SweepEvent::Kind::kResumed, "resumed");
    }
    if (control_.aborted()) return MakeError(ErrorCode::kCancelled, "sweep aborted");
    return {};
  }

  Status Operator(OperatorRequest r) {
    if (!hooks_.operator_request) return {};
    return hooks_.operator_request(r);
  }

  // A whole scan (start, read, stop).
  Result<traverse::RigSamples> Sample(double seconds) {
    return Observed(traverse::SampleRig(rig_, seconds, control_.token()));
  }
  // A stretch of the scan that Settle and Dwell run within (see Settle).
  Result<traverse::RigSamples> Read(double seconds) {
    return Observed(traverse::ReadSamples(rig_, seconds, control_.token()));
  }
  Result<traverse::RigSamples> Observed(Result<traverse::RigSamples> samples) {
    if (samples && hooks_.on_samples) hooks_.on_samples(*samples);
    return samples;
  }

  Status Zero(ZeroReading::When when) {
    Emit(SweepEvent::Kind::kStage, when == ZeroReading::When::kBefore ? "zero" : "zero after");
    if (auto ok = Operator(OperatorRequest::kCoverProbe); !ok) return ok;
    auto s = Sample(plan_.zero.time_s);
    if (!s) return std::unexpected(s.error());
    ZeroReading z = ZeroFromSamples(*s, rig_.scan.rate_hz, when, options_.reduction.mad_threshold);
    z.taken_ns = clock_.Now().count();
    if (auto ok = store_.SaveZero(id_, z); !ok) return ok;
    if (when == ZeroReading::When::kBefore) zero_ = z;
    return Operator(OperatorRequest::kUncoverProbe);
  }

  Status WaitForTunnel() {
    if (auto ok = traverse::StartSampling(rig_); !ok) return ok;
    Status ok = TunnelReadings();
    if (ok) return traverse::StopSampling(rig_);
    (void)traverse::StopSampling(rig_);
    return ok;
  }

  // More than `required - 1` of the last `window` q readings within tolerance of the target.
  Status TunnelReadings() {
    Emit(SweepEvent::Kind::kStage, "tunnel");
    const TunnelRule& rule = plan_.tunnel;
    std::vector<double> readings;
    const Nanoseconds deadline = clock_.Now() + Seconds(rule.timeout_s);
    while (clock_.Now() < deadline) {
      if (auto ok = Checkpoint(); !ok) return ok;
      auto s = Read(rule.reading_s);
      if (!s) return std::unexpected(s.error());
      const RawSamples raw = SeriesByRole(*s, rig_.scan.rate_hz, zero_ ? &*zero_ : nullptr);
      const auto& q = raw.pa[static_cast<int>(ChannelRole::kDynamic)];
      double mean = 0.0;
      for (double v : q) mean += v;
      readings.push_back(q.empty() ? kNaN : mean / static_cast<double>(q.size()));
      if (static_cast<int>(readings.size()) < rule.window) continue;
      std::vector<double> last(readings.end() - rule.window, readings.end());
      double target = 0.0;
      if (rule.target_q_pa) {
        target = *rule.target_q_pa;
      } else {
        std::vector<double> sorted = last;
        std::sort(sorted.begin(), sorted.end());
        target = sorted[sorted.size() / 2];
      }
      const auto within = std::count_if(last.begin(), last.end(), [&](double v) {
        return std::abs(v - target) <= rule.tolerance_fraction * target;
      });
      if (within >= rule.required && target > 0.0) {
        tunnel_q_ = target;
        return {};
      }
    }
    return MakeError(ErrorCode::kIo, "tunnel speed not steady within " +
                                         std::to_string(rule.timeout_s) + " s (q readings " +
                                         std::to_string(readings.empty() ? 0.0 : readings.back()) +
                                         " Pa last)");
  }

  Status Settle(double& settle_s) {
    const SettlePolicy& p = plan_.settle;
    const Nanoseconds t0 = clock_.Now();
    if (!clock_.SleepFor(Seconds(p.time_s), control_.token())) {
      return MakeError(ErrorCode::kCancelled, "sweep aborted");
    }
    // The scan runs from here to the end of the dwell, so settling windows and dwell chunks
    // are one contiguous record (StopSampling in SettleAndDwell).
    if (auto ok = traverse::StartSampling(rig_); !ok) return ok;
    if (p.mode == SettlePolicy::Mode::kSteady) {
      // Steady: every hole's window mean moved by less than the tolerance plus three standard
      // errors of the difference (the noise of a short window must not read as settling).
      std::optional<std::array<ChannelStatistics, 5>> previous;
      while (ToSeconds(clock_.Now() - t0) < p.max_s) {
        auto s = Read(p.window_s);
        if (!s) return std::unexpected(s.error());
        std::array<ChannelStatistics, 5> now{};
        for (int h = 0; h < 5; ++h) {
          now[h] = SeriesStatistics(s->hole_pa[h], options_.reduction.mad_threshold);
        }
        bool steady = previous.has_value();
        for (int h = 0; h < 5 && previous; ++h) {
          const ChannelStatistics& a = (*previous)[h];
          const ChannelStatistics& b = now[h];
          const double noise =
              std::isfinite(a.sem) && std::isfinite(b.sem) ? 3.0 * std::hypot(a.sem, b.sem) : 0.0;
          steady = steady && std::abs(b.mean - a.mean) <= p.tolerance_fraction * tunnel_q_ + noise;
        }
        if (steady) break;
        previous = now;
      }
    }
    settle_s = ToSeconds(clock_.Now() - t0);
    return {};
  }

  Result<traverse::RigSamples> Dwell(double& dwell_s) {
    const DwellPolicy& d = plan_.dwell;
    const Nanoseconds t0 = clock_.Now();
    if (d.mode == DwellPolicy::Mode::kFixed) {
      auto s = Read(d.time_s);
      dwell_s = ToSeconds(clock_.Now() - t0);
      return s;
    }
    traverse::RigSamples all;
    while (true) {
      auto s = Read(d.chunk_s);
      if (!s) return std::unexpected(s.error());
      traverse::AppendSamples(all, *s);
      dwell_s = ToSeconds(clock_.Now() - t0);
      if (dwell_s + 1e-9 < d.min_s) continue;
      if (dwell_s + 1e-9 >= d.max_s) break;
      const RawSamples raw = SeriesByRole(all, rig_.scan.rate_hz, zero_ ? &*zero_ : nullptr);
      const CoefficientErrors e = CoefficientStandardErrors(raw, options_.reduction);
      if (e.cp_yaw_sem <= d.target_sem && e.cp_pitch_sem <= d.target_sem) break;
    }
    return all;
  }

  Result<traverse::RigSamples> SettleAndDwell(double& settle_s, double& dwell_s) {
    if (auto ok = Settle(settle_s); !ok) return std::unexpected(ok.error());
    auto samples = Dwell(dwell_s);
    if (!samples) return samples;  // the failed read stopped the scan
    if (auto ok = traverse::StopSampling(rig_); !ok) return std::unexpected(ok.error());
    return samples;
  }

  Status Measure(const PlannedPoint& p) {
    const Nanoseconds t0 = clock_.Now();
    SweepPoint point;
    point.index = p.index;
    point.pass = p.pass;
    point.kind = p.kind;
    point.pitch_deg = p.pitch_deg;
    point.yaw_deg = p.yaw_deg;
    point.started_ns = t0.count();
    if (auto ok = rig_.traverse->MoveToStage({p.pitch_deg, p.yaw_deg}, control_.token()); !ok) {
      return ok;
    }
    // After the move: what is measured then depends on the point and the path into it only.
    if (hooks_.begin_point) hooks_.begin_point(p.index);
    auto status = rig_.traverse->QueryStatus();
    if (!status) return std::unexpected(status.error());
    point.measured_pitch_deg = status->pitch.position_deg;
    point.measured_yaw_deg = status->yaw.position_deg;
    point.alpha_deg = units::RadToDeg(status->flow.alpha_rad);
    point.beta_deg = units::RadToDeg(status->flow.beta_rad);
    auto samples = SettleAndDwell(point.settle_s, point.dwell_s);
    if (!samples) return std::unexpected(samples.error());
    point.flags = samples->flags;
    point.missing_frames = samples->missing_frames;
    const RawSamples raw = SeriesByRole(*samples, rig_.scan.rate_hz, zero_ ? &*zero_ : nullptr);
    ReduceInto(raw, rig_.ambient, options_.reduction, point);
    point.finished_ns = clock_.Now().count();
    if (auto ok = store_.CommitPoint(id_, point, options_.keep_raw_samples ? &raw : nullptr); !ok) {
      return ok;
    }
    done_.insert(p.index);
    ++summary_.committed;
    point_time_ += clock_.Now() - t0;
    Emit(SweepEvent::Kind::kPoint,
         "point " + std::to_string(done_.size()) + "/" + std::to_string(points_.size()), &point);
    return {};
  }

  Status Body() {
    if (auto ok = store_.SetSweepStatus(id_, SweepStatus::kRunning); !ok) return ok;
    auto committed = store_.CommittedIndices(id_);
    if (!committed) return std::unexpected(committed.error());
    done_.insert(committed->begin(), committed->end());
    summary_.skipped = static_cast<int>(done_.size());
    auto zeros = store_.LoadZeros(id_);
    if (!zeros) return std::unexpected(zeros.error());
    bool zero_after_done = false;
    for (const ZeroReading& z : *zeros) {
      if (z.when == ZeroReading::When::kBefore) zero_ = z;
      if (z.when == ZeroReading::When::kAfter) zero_after_done = true;
    }
    Emit(SweepEvent::Kind::kStage, "connect");
    if (auto ok = traverse::ConnectRig(rig_); !ok) return ok;
    Emit(SweepEvent::Kind::kStage, "home");
    if (auto ok = rig_.traverse->Home(control_.token()); !ok) return ok;
    if (plan_.zero.before && !zero_) {
      if (auto ok = Zero(ZeroReading::When::kBefore); !ok) return ok;
    }
    if (auto ok = WaitForTunnel(); !ok) return ok;
    bool first = true;
    for (std::size_t i = 0; i < points_.size(); ++i) {
      const PlannedPoint& p = points_[i];
      if (done_.contains(p.index)) continue;
      if (auto ok = Checkpoint(); !ok) return ok;
      // Resuming: approach from the last committed point, as the uninterrupted run did.
      if (first && i > 0 && done_.contains(points_[i - 1].index)) {
        const PlannedPoint& prev = points_[i - 1];
        Emit(SweepEvent::Kind::kStage, "re-visit point " + std::to_string(prev.index));
        if (auto ok = rig_.traverse->MoveToStage({prev.pitch_deg, prev.yaw_deg}, control_.token());
            !ok) {
          return ok;
        }
        if (hooks_.begin_point) hooks_.begin_point(prev.index);
        double settle = 0.0, dwell = 0.0;
        if (auto s = SettleAndDwell(settle, dwell); !s) return std::unexpected(s.error());
      }
      first = false;
      if (auto ok = Measure(p); !ok) return ok;
    }
    if (plan_.zero.after && !zero_after_done) {
      if (auto ok = Zero(ZeroReading::When::kAfter); !ok) return ok;
    }
    return {};
  }

  traverse::Rig& rig_;
  const SweepPlan& plan_;
  const std::vector<PlannedPoint>& points_;
  ProbeStore& store_;
  std::int64_t id_;
  Clock& clock_;
  const SweepRunOptions& options_;
  const SweepHooks& hooks_;
  SweepControl& control_;
  SweepRunSummary summary_;
  std::set<int> done_;
  std::optional<ZeroReading> zero_;
  double tunnel_q_ = kNaN;
  Nanoseconds point_time_{0};
};

}  // namespace

SweepRunSummary RunSweep(traverse::Rig& rig, const SweepPlan& plan,
                         const std::vector<PlannedPoint>& points, ProbeStore& store,
                         std::int64_t sweep_id, Clock& clock, const SweepRunOptions& options,
                         const SweepHooks& hooks, SweepControl& control) {
  Runner runner(rig, plan, points, store, sweep_id, clock, options, hooks, control);
  return runner.Run();
}

}  // namespace probecal::calibration
