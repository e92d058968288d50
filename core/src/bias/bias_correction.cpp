// Options, the calibration segment and the staged methods of the bias correction
// (bias_correction.hpp); the joint method is in joint.cpp.
#include "probecal/core/bias/bias_correction.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "bias_internal.hpp"

namespace probecal::bias {

namespace {

using detail::Kind;
using detail::Vector5;

std::string Format(const char* format, double a, double b = 0.0, double c = 0.0) {
  char text[200];
  std::snprintf(text, sizeof text, format, a, b, c);
  return text;
}

// Sign changes of v (ignoring |v| < 1 m/s).
int DirectionChanges(std::span<const double> v) {
  int changes = 0, last = 0;
  for (double x : v) {
    if (!(std::abs(x) >= 1.0)) continue;
    const int s = x > 0.0 ? 1 : -1;
    if (last != 0 && s != last) ++changes;
    last = s;
  }
  return changes;
}

int SegmentDirectionChanges(const flight::AlignedFlight& a, std::size_t begin, std::size_t end) {
  const std::span<const double> e(a.ve.data() + begin, end - begin);
  const std::span<const double> n(a.vn.data() + begin, end - begin);
  const Conditioning c = ChooseConditioning(e, n);
  return DirectionChanges(c.axis == "east" ? e : n);
}

double Median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

std::string_view ToString(BiasMethod m) {
  switch (m) {
    case BiasMethod::kStaged:
      return "staged";
    case BiasMethod::kPaperLiteral:
      return "paper";
    case BiasMethod::kJoint:
      return "joint";
  }
  return "";
}

std::string_view ToString(BiasObjective o) {
  return o == BiasObjective::kConditioned ? "conditioned" : "variance";
}

Result<BiasMethod> ParseBiasMethod(std::string_view text) {
  for (BiasMethod m : {BiasMethod::kStaged, BiasMethod::kPaperLiteral, BiasMethod::kJoint}) {
    if (text == ToString(m)) return m;
  }
  return MakeError(ErrorCode::kInvalidArgument,
                   "unknown method '" + std::string(text) + "' (staged, paper or joint)");
}

Result<BiasObjective> ParseBiasObjective(std::string_view text) {
  if (text == "conditioned") return BiasObjective::kConditioned;
  if (text == "variance") return BiasObjective::kVariance;
  return MakeError(ErrorCode::kInvalidArgument,
                   "unknown objective '" + std::string(text) + "' (conditioned or variance)");
}

Status BiasCorrectionOptions::Validate() const {
  const auto bad = [](const std::string& what) {
    return MakeError(ErrorCode::kInvalidArgument, "bias correction: " + what);
  };
  if (!(max_angle_deg > 0.0 && max_angle_deg <= 45.0)) return bad("max_angle_deg in (0, 45]");
  if (!(max_phi_deg > 0.0 && max_phi_deg <= max_angle_deg)) {
    return bad("max_phi_deg in (0, max_angle_deg]");
  }
  if (!(zeta_min > 0.0 && zeta_min < 1.0 && zeta_max > 1.0 && zeta_max < 4.0)) {
    return bad("zeta bounds must bracket 1 (0 < min < 1 < max < 4)");
  }
  if (!(max_abs_dt_s > 0.0 && max_abs_dt_s <= 30.0)) return bad("max_abs_dt_s in (0, 30]");
  if (!(highpass_hz > 0.0)) return bad("highpass_hz must be > 0");
  if (!(dt_scan_step_s > 0.0 && dt_scan_step_s <= max_abs_dt_s)) {
    return bad("dt_scan_step_s in (0, max_abs_dt_s]");
  }
  if (rounds < 1 || rounds > 20) return bad("rounds in 1..20");
  if (max_evaluations_per_stage < 10) return bad("max_evaluations_per_stage >= 10");
  if (!(min_segment_s > 0.0)) return bad("min_segment_s must be > 0");
  if (min_direction_changes < 0) return bad("min_direction_changes >= 0");
  if (segment_s && !((*segment_s)[0] >= 0.0 && (*segment_s)[1] > (*segment_s)[0] &&
                     std::isfinite((*segment_s)[1]))) {
    return bad("segment T0:T1 needs 0 <= T0 < T1");
  }
  return {};
}

Result<SegmentReport> ChooseSegment(const flight::AlignedFlight& a,
                                    const BiasCorrectionOptions& o) {
  const std::size_t n = a.size();
  if (n < 2 || !(a.output_rate_hz > 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "bias: the aligned flight is empty");
  }
  const double rate = a.output_rate_hz;
  SegmentReport s;
  if (o.segment_s) {
    const double t_end = static_cast<double>(n - 1) / rate;
    if ((*o.segment_s)[0] >= t_end) {
      return MakeError(ErrorCode::kInvalidArgument,
                       Format("bias: the segment starts at %.1f s, after the flight's end (%.1f s)",
                              (*o.segment_s)[0], t_end));
    }
    s.begin = static_cast<std::size_t>(std::lround((*o.segment_s)[0] * rate));
    s.end = std::min(n, static_cast<std::size_t>(std::lround((*o.segment_s)[1] * rate)));
    s.reason = "given";
  } else {
    // Steady ground speed, not climbing or sinking fast: no take-off, landing or dash.
    std::vector<double> gs(n);
    for (std::size_t i = 0; i < n; ++i) gs[i] = std::hypot(a.vn[i], a.ve[i]);
    std::vector<double> finite;
    for (double g : gs) {
      if (std::isfinite(g)) finite.push_back(g);
    }
    const double median = Median(finite);
    if (!(median > 3.0)) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "bias: no segment in flight (median ground speed below 3 m/s); give "
                       "--segment T0:T1");
    }
    const auto gap = static_cast<std::size_t>(2.0 * rate);
    std::size_t best_begin = 0, best_end = 0, run_begin = 0, last_steady = 0;
    bool in_run = false;
    for (std::size_t i = 0; i <= n; ++i) {
      const bool steady =
          i < n && std::abs(gs[i] - median) <= 0.35 * median && std::abs(a.vd[i]) < 3.0;
      if (steady) {
        if (!in_run || i - last_steady > gap) run_begin = i;
        in_run = true;
        last_steady = i;
      }
      if (in_run && (i == n || (!steady && i - last_steady > gap))) {
        if (last_steady + 1 - run_begin > best_end - best_begin) {
          best_begin = run_begin;
          best_end = last_steady + 1;
        }
        in_run = false;
      }
    }
    const auto trim = static_cast<std::size_t>(5.0 * rate);
    if (best_end > best_begin + 2 * trim) {
      best_begin += trim;
      best_end -= trim;
    }
    s.begin = best_begin;
    s.end = best_end;
    s.reason = Format(
        "automatic: the longest stretch of steady ground speed (%.1f m/s +- 35 %%, "
        "|vertical| < 3 m/s), 5 s trimmed at each end",
        median);
  }
  s.t0_s = static_cast<double>(s.begin) / rate;
  s.t1_s = static_cast<double>(s.end) / rate;
  if (s.end <= s.begin || s.t1_s - s.t0_s < o.min_segment_s) {
    return MakeError(ErrorCode::kInvalidArgument,
                     Format("bias: the segment %.1f-%.1f s is shorter than min_segment_s (%.0f s)",
                            s.t0_s, s.t1_s, o.min_segment_s));
  }
  s.direction_changes = SegmentDirectionChanges(a, s.begin, s.end);
  return s;
}

Result<BiasCorrectionSummary> EstimateBiases(const flight::FlightConfig& config,
                                             const flight::AlignedFlight& aligned,
                                             const ProbeCalibration& calibration,
                                             const BiasCorrectionOptions& o,
                                             const ProgressCallback& progress) {
  const auto t_start = std::chrono::steady_clock::now();
  if (auto ok = o.Validate(); !ok) return std::unexpected(ok.error());
  auto segment = ChooseSegment(aligned, o);
  if (!segment) return std::unexpected(segment.error());
  auto problem = BiasProblem::Build(config, aligned, calibration, segment->begin, segment->end,
                                    o.max_abs_dt_s);
  if (!problem) return std::unexpected(problem.error());
  BiasCorrectionSummary out;
  out.method = ToString(o.method);
  out.segment = *segment;
  out.segment.begin = problem->begin();
  out.segment.end = problem->end();
  out.segment.t0_s = static_cast<double>(problem->begin()) / problem->rate_hz();
  out.segment.t1_s = static_cast<double>(problem->end()) / problem->rate_hz();
  out.notes = problem->notes();

  detail::Evaluator eval(*problem, o);
  const Kind kind =
      o.objective == BiasObjective::kConditioned ? Kind::kConditioned : Kind::kVariance;
  out.objective = detail::Describe(kind);
  out.conditioning_axis = eval.conditioning().axis;
  // Enough valid samples, and both sides of the conditioning.
  {
    SegmentWind w;
    if (auto ok = problem->Evaluate({}, w); !ok) return std::unexpected(ok.error());
    std::size_t valid = 0;
    for (std::size_t i = 0; i < w.size(); ++i) {
      valid += std::isfinite(w.east[i]) && std::isfinite(w.north[i]) && std::isfinite(w.up[i]);
    }
    if (valid < w.size() * 8 / 10) {
      return MakeError(ErrorCode::kInvalidArgument,
                       Format("bias: only %.0f %% of the segment has a valid wind (NaN inputs or "
                              "flow outside the calibration); choose another segment",
                              100.0 * static_cast<double>(valid) / static_cast<double>(w.size())));
    }
    const Conditioning& c = eval.conditioning();
    const std::size_t side = std::min(c.positive, c.negative);
    if (kind == Kind::kConditioned && (segment->direction_changes < 1 || side < w.size() / 20)) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "bias: the segment has no direction changes to condition on (Eqs. 12-14); "
                       "use --objective variance or another segment");
    }
    if (segment->direction_changes < o.min_direction_changes) {
      out.warnings.push_back("the segment has only " + std::to_string(segment->direction_changes) +
                             " direction changes (want " + std::to_string(o.min_direction_changes) +
                             "); the biases may be poorly determined");
    }
  }
  const detail::Bounds bounds = detail::MakeBounds(o);
  Vector5 x = ToArray(BiasParameters{});
  out.objective_before = eval(kind, x);
  out.mean_w_before = std::sqrt(eval(Kind::kMeanVertical, x));
  eval.set_dt_cutoff(o.highpass_hz);
  out.highpass_variance_before = eval(Kind::kHighPass, x);

  const auto report = [&](double f, const char* what) { return ReportProgress(progress, f, what); };
  const auto cancelled = [] {
    return MakeError(ErrorCode::kCancelled, "bias correction cancelled");
  };
  if (o.method == BiasMethod::kPaperLiteral) {
    for (int round = 0; round < 2; ++round) {
      if (!report(0.5 * round, "bias correction (paper order)")) return cancelled();
      out.stages.push_back(detail::Minimise(eval, kind, {kDeltaT}, x, bounds, "dt", out.warnings));
      out.stages.push_back(detail::Minimise(eval, Kind::kMeanVertical, {kDeltaTheta}, x, bounds,
                                            "dtheta", out.warnings));
      out.stages.push_back(detail::Minimise(eval, kind, {kZeta, kDeltaPhi, kDeltaGamma}, x, bounds,
                                            "zeta, dphi, dgamma", out.warnings));
    }
  } else {
    if (!report(0.0, "bias correction: dt scan")) return cancelled();
    out.stages.push_back(detail::RefineDeltaT(eval, x, bounds, o.dt_scan_step_s, out.warnings));
    if (o.method == BiasMethod::kJoint) {
      // A start inside the basin: one staged round, then all five together.
      out.stages.push_back(detail::Minimise(eval, Kind::kMeanVertical, {kDeltaTheta}, x, bounds,
                                            "dtheta", out.warnings));
      out.stages.push_back(detail::Minimise(eval, kind, {kZeta, kDeltaPhi, kDeltaGamma}, x, bounds,
                                            "zeta, dphi, dgamma", out.warnings));
      out.stages.push_back(detail::RefineDeltaT(eval, x, bounds, o.dt_scan_step_s, out.warnings));
      out.warnings.clear();  // the joint solve decides what ends at a bound
      if (!report(0.3, "bias correction: joint solve")) return cancelled();
      if (auto ok = detail::SolveJoint(eval, x, bounds, out); !ok) {
        return std::unexpected(ok.error());
      }
    } else {
      for (int round = 0; round < o.rounds; ++round) {
        if (!report(0.1 + 0.9 * round / o.rounds, "bias correction")) return cancelled();
        out.stages.push_back(detail::Minimise(eval, Kind::kMeanVertical, {kDeltaTheta}, x, bounds,
                                              "dtheta", out.warnings));
        out.stages.push_back(detail::Minimise(eval, kind, {kZeta, kDeltaPhi, kDeltaGamma}, x,
                                              bounds, "zeta, dphi, dgamma", out.warnings));
        out.stages.push_back(detail::RefineDeltaT(eval, x, bounds, o.dt_scan_step_s, out.warnings));
      }
    }
  }
  // Warnings of earlier rounds that later rounds moved away from are kept once each.
  std::sort(out.warnings.begin(), out.warnings.end());
  out.warnings.erase(std::unique(out.warnings.begin(), out.warnings.end()), out.warnings.end());
  out.parameters = FromArray(x);
  out.objective_after = eval(kind, x);
  out.mean_w_after = std::sqrt(eval(Kind::kMeanVertical, x));
  const double dt_cutoff = eval.dt_cutoff();
  eval.set_dt_cutoff(o.highpass_hz);
  out.highpass_variance_after = eval(Kind::kHighPass, x);
  out.notes.push_back(dt_cutoff > 0.0
                          ? Format("dt from the horizontal wind high-passed at %.2f Hz", dt_cutoff)
                          : std::string("dt from the horizontal variance (Eq. 15)"));
  out.iterations = eval.evaluations();
  out.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  report(1.0, "bias correction done");
  return out;
}

}  // namespace probecal::bias
