// Options, the calibration segment and the staged methods of the bias correction
// (bias_correction.hpp); the joint method is in joint.cpp.
#include "probecal/core/bias/bias_correction.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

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

// The calibration's cross-validation RMSE at its chosen orders, as floors of the biases it
// cannot be told from: alpha -> dtheta, beta -> dgamma (and dphi, through alpha), the pressure
// coefficients -> zeta (|U_r| goes with sqrt(zeta q)). The worst of its speeds.
Vector5 CalibrationFloor(const ProbeCalibration& calibration) {
  Vector5 floor{};
  for (const SpeedCalibration& s : calibration.speeds) {
    if (s.cv_rmse.rows() == 0 || s.cv_rmse.cols() < kSurfaceOutputCount) continue;
    const auto orders = s.Orders();
    std::array<double, kSurfaceOutputCount> rmse{};
    for (int o = 0; o < kSurfaceOutputCount; ++o) {
      const Eigen::Index row = std::clamp<Eigen::Index>(
          orders[static_cast<std::size_t>(o)] - s.cv_min_order, 0, s.cv_rmse.rows() - 1);
      const double v = s.cv_rmse(row, o);
      rmse[static_cast<std::size_t>(o)] = std::isfinite(v) ? v : 0.0;
    }
    floor[kDeltaTheta] = std::max(floor[kDeltaTheta], rmse[0]);
    floor[kDeltaGamma] = std::max(floor[kDeltaGamma], rmse[1]);
    floor[kDeltaPhi] = std::max(floor[kDeltaPhi], rmse[1]);
    floor[kZeta] = std::max(floor[kZeta], std::hypot(rmse[2], rmse[3]));
  }
  // zeta is never known better than 0.02 %: the surfaces' error at the flight's own flow angles
  // is not their rms over the grid (the synthetic flights' zeta came out 1.0-1.6e-4 off against
  // a cross-validation floor of 5e-5), and the air density enters q too (0.05 K is 1.7e-4).
  floor[kZeta] = std::max(floor[kZeta], 2e-4);
  return floor;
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
  if (spread_parts < 0 || spread_parts > 20) return bad("spread_parts in 0..20");
  if (max_samples != 0 && max_samples < 2000) return bad("max_samples 0 or >= 2000");
  if (!(fine_window_s == 0.0 || fine_window_s >= 20.0)) return bad("fine_window_s 0 or >= 20");
  if (segment_s && !((*segment_s)[0] >= 0.0 && (*segment_s)[1] > (*segment_s)[0] &&
                     std::isfinite((*segment_s)[1]))) {
    return bad("segment T0:T1 needs 0 <= T0 < T1");
  }
  return {};
}

namespace {

// The orbit frequency from the segment's heading and the drop of the wind speed's peak there.
void MeasureOrbitPeak(const BiasProblem& problem, const Vector5& x, BiasCorrectionSummary& out) {
  auto f = OrbitFrequencyFromHeading(problem.yaw_deg(), problem.rate_hz());
  if (!f) {
    out.notes.push_back("no orbit peak: " + f.error().message);
    return;
  }
  SegmentWind before, after;
  if (!problem.Evaluate({}, before) || !problem.Evaluate(FromArray(x), after)) return;
  std::vector<double> sb(before.size()), sa(after.size());
  for (std::size_t i = 0; i < sb.size(); ++i) {
    sb[i] = std::hypot(before.east[i], before.north[i]);
    sa[i] = std::hypot(after.east[i], after.north[i]);
  }
  auto drop = MeasureOrbitPeakDrop(sb, sa, *f, problem.rate_hz());
  if (!drop) {
    out.notes.push_back("no orbit peak: " + drop.error().message);
    return;
  }
  out.orbit_peak = *drop;
}

// The correction on one segment; the significance gate (with `parts`, the same on disjoint
// parts of the segment, when known), the orbit peak and the covariance at the result.
Result<BiasCorrectionSummary> EstimateOnce(const flight::FlightConfig& config,
                                           const flight::AlignedFlight& aligned,
                                           const ProbeCalibration& calibration,
                                           const BiasCorrectionOptions& o,
                                           const std::optional<detail::PartsEvidence>& parts,
                                           const ProgressCallback& progress) {
  const auto t_start = std::chrono::steady_clock::now();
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

  out.calibration_floor = CalibrationFloor(calibration);
  detail::Evaluator eval(*problem, o);
  eval.set_floor(out.calibration_floor);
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
    if (kind == Kind::kConditioned &&
        (segment->direction_changes < 1 || side < eval.coarse().size() / 20)) {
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
  detail::Mask5 all;
  all.fill(true);
  if (o.method == BiasMethod::kPaperLiteral) {
    if (!report(0.0, "bias correction (paper order)")) return cancelled();
    detail::PaperRounds(eval, kind, x, bounds, all, out);
  } else {
    if (!report(0.0, "bias correction: dt scan")) return cancelled();
    out.stages.push_back(
        detail::RefineDeltaT(eval, x, bounds, o.dt_scan_step_s, true, out.warnings));
    if (o.method == BiasMethod::kJoint) {
      // A start inside the basin: one staged round; then all the segment determines together
      // (a parameter it does not determine held at its null value: no prior presented as an
      // estimate).
      detail::StagedRound(eval, kind, x, bounds, all, 1.0, true, out);
      out.warnings.clear();  // the joint solve decides what ends at a bound
      detail::Mask5 free = all;
      if (o.gate) {
        if (auto ok = detail::HoldBlind(eval, x, free, out); !ok)
          return std::unexpected(ok.error());
      }
      if (!report(0.3, "bias correction: joint solve")) return cancelled();
      if (auto ok = detail::SolveJoint(eval, x, bounds, free, out); !ok) {
        return std::unexpected(ok.error());
      }
    } else {
      // Later rounds start near the minimum: smaller first steps, and dt scanned near it (the
      // first round's scan, with the angles and zeta corrected, covers the whole range again).
      for (int round = 0; round < o.rounds; ++round) {
        if (!report(0.1 + 0.9 * round / o.rounds, "bias correction")) return cancelled();
        detail::StagedRound(eval, kind, x, bounds, all, round == 0 ? 1.0 : 0.2, round == 0, out);
      }
    }
  }
  if (!report(0.9, "bias correction: significance")) return cancelled();
  if (auto ok = detail::GateParameters(eval, kind, x, bounds, parts, out); !ok) {
    return std::unexpected(ok.error());
  }
  x = ToArray(out.parameters);
  // Warnings of earlier rounds that later rounds moved away from are kept once each.
  std::sort(out.warnings.begin(), out.warnings.end());
  out.warnings.erase(std::unique(out.warnings.begin(), out.warnings.end()), out.warnings.end());
  out.objective_after = eval(kind, x);
  out.mean_w_after = std::sqrt(eval(Kind::kMeanVertical, x));
  const double dt_cutoff = eval.dt_cutoff();
  out.dt_systematic_s = eval.dt_systematic();
  out.dt_scan_sigma_s = eval.dt_scan_sigma();
  eval.set_dt_cutoff(o.highpass_hz);
  out.highpass_variance_after = eval(Kind::kHighPass, x);
  out.notes.push_back(dt_cutoff > 0.0
                          ? Format("dt from the horizontal wind high-passed at %.2f Hz", dt_cutoff)
                          : std::string("dt from the horizontal variance (Eq. 15)"));
  out.iterations = eval.evaluations();
  out.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  MeasureOrbitPeak(*problem, x, out);
  return out;
}

}  // namespace

std::array<double, kParameters> Uncertainty(const BiasCorrectionSummary& s) {
  std::array<double, kParameters> u;
  u.fill(std::numeric_limits<double>::quiet_NaN());
  for (std::size_t k = 0; k < u.size(); ++k) {
    if (s.sigma) u[k] = (*s.sigma)[k];
    if (s.sigma_segments && !(u[k] >= (*s.sigma_segments)[k])) u[k] = (*s.sigma_segments)[k];
  }
  if (!(u[kDeltaT] >= s.dt_scan_sigma_s)) u[kDeltaT] = s.dt_scan_sigma_s;
  u[kDeltaT] = std::hypot(u[kDeltaT], s.dt_systematic_s);
  for (std::size_t k = 0; k < u.size(); ++k) u[k] = std::hypot(u[k], s.calibration_floor[k]);
  // Not applied: what the data say of the bias that may remain, at most half its range.
  static constexpr std::array<double, kParameters> kHalfRange = {10.0, 3.0, 10.0, 0.2, 5.0};
  for (std::size_t k = 0; k < u.size(); ++k) {
    if (s.decisions[k].applied) continue;
    const double d = s.decisions[k].sigma;
    u[k] = std::isfinite(d) ? std::min(d, kHalfRange[k]) : kHalfRange[k];
  }
  return u;
}

Result<BiasCorrectionSummary> EstimateBiases(const flight::FlightConfig& config,
                                             const flight::AlignedFlight& aligned,
                                             const ProbeCalibration& calibration,
                                             const BiasCorrectionOptions& o,
                                             const ProgressCallback& progress) {
  if (auto ok = o.Validate(); !ok) return std::unexpected(ok.error());
  const int parts = o.spread_parts > 1 ? o.spread_parts : 0;
  const double share = 1.0 / (1.0 + parts);
  const auto scaled = [&](double from) {
    return ProgressCallback([&, from](double f, std::string_view what) {
      return ReportProgress(progress, from + share * f, what);
    });
  };
  // The spread over disjoint parts first (each part corrected with every parameter free), so
  // the significance gate of the whole segment can weigh it.
  std::vector<BiasParameters> part_parameters;
  std::optional<detail::PartsEvidence> evidence;
  std::vector<std::string> notes;
  int part_iterations = 0;
  double part_seconds = 0.0;
  if (parts > 0) {
    auto segment = ChooseSegment(aligned, o);
    if (!segment) return std::unexpected(segment.error());
    const double rate = aligned.output_rate_hz;
    const double t0 = static_cast<double>(segment->begin) / rate;
    const double length = (static_cast<double>(segment->end) / rate - t0) / parts;
    if (length < o.min_segment_s) {
      notes.push_back(
          Format("no segment spread: %.0f parts of %.0f s are shorter than "
                 "min_segment_s",
                 static_cast<double>(parts), length));
    } else {
      BiasCorrectionOptions po = o;
      po.spread_parts = 0;
      po.gate = false;
      std::array<double, kParameters> sum{}, sum2{};
      for (int k = 0; k < parts; ++k) {
        po.segment_s = std::array<double, 2>{t0 + k * length, t0 + (k + 1) * length};
        auto part = EstimateOnce(config, aligned, calibration, po, std::nullopt, scaled(share * k));
        if (!part) {
          if (part.error().code == ErrorCode::kCancelled) return std::unexpected(part.error());
          notes.push_back(Format("no segment spread: part %.0f-%.0f s failed: ", (*po.segment_s)[0],
                                 (*po.segment_s)[1]) +
                          part.error().message);
          part_parameters.clear();
          break;
        }
        part_parameters.push_back(part->parameters);
        const auto v = ToArray(part->parameters);
        for (std::size_t i = 0; i < v.size(); ++i) {
          sum[i] += v[i];
          sum2[i] += v[i] * v[i];
        }
        part_iterations += part->iterations;
        part_seconds += part->elapsed_s;
      }
      if (static_cast<int>(part_parameters.size()) == parts) {
        detail::PartsEvidence e;
        e.count = parts;
        for (std::size_t i = 0; i < e.spread.size(); ++i) {
          e.mean[i] = sum[i] / parts;
          const double var = std::max(0.0, (sum2[i] - parts * e.mean[i] * e.mean[i]) / (parts - 1));
          e.spread[i] = std::sqrt(var / parts);
        }
        evidence = e;
        notes.push_back(Format("sigma_segments: the spread of %.0f disjoint parts of %.0f s",
                               static_cast<double>(parts), length));
      }
    }
  }
  auto out = EstimateOnce(config, aligned, calibration, o, evidence, scaled(share * parts));
  if (!out) return out;
  out->part_parameters = std::move(part_parameters);
  if (evidence) out->sigma_segments = evidence->spread;
  out->iterations += part_iterations;
  out->elapsed_s += part_seconds;
  out->notes.insert(out->notes.end(), notes.begin(), notes.end());
  ReportProgress(progress, 1.0, "bias correction done");
  return out;
}

}  // namespace probecal::bias
