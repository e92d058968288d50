// Monte Carlo propagation of point scatter and transducer accuracy through the fit.
#include "probecal/calibration/calibration_uncertainty.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "probecal/core/apply_calibration.hpp"
#include "probecal/core/statistics.hpp"

namespace probecal::calibration {
void SummariseUncertainty(UncertaintyMap& m) {
  std::vector<double> a, b, u;
  for (const auto& p : m.points) {
    a.push_back(p.sigma_alpha_deg);
    b.push_back(p.sigma_beta_deg);
    u.push_back(p.sigma_speed_rel);
  }
  if (a.empty()) return;
  m.median_sigma_alpha_deg = stats::Median(a);
  m.median_sigma_beta_deg = stats::Median(b);
  m.median_sigma_speed_rel = stats::Median(u);
  m.max_sigma_alpha_deg = *std::max_element(a.begin(), a.end());
  m.max_sigma_beta_deg = *std::max_element(b.begin(), b.end());
  m.max_sigma_speed_rel = *std::max_element(u.begin(), u.end());
}

Status UncertaintyOptions::Validate() const {
  if (draws < 5 || draws > 10000) {
    return MakeError(ErrorCode::kInvalidArgument, "uncertainty: draws must be in 5..10000");
  }
  if (!(transducer_sigma_pa >= 0.0) || !std::isfinite(transducer_sigma_pa)) {
    return MakeError(ErrorCode::kInvalidArgument, "uncertainty: transducer sigma must be >= 0");
  }
  return {};
}

Result<UncertaintyMap> PropagateCalibrationUncertainty(
    const ProbeDescription& probe, const std::vector<SpeedData>& speeds,
    const std::vector<std::vector<PointScatter>>& scatter, const FitOptions& fit_options,
    const UncertaintyOptions& options, const ProgressCallback& progress) {
  if (auto ok = options.Validate(); !ok) return std::unexpected(ok.error());
  // The judging points, with their nominal pressures.
  std::vector<const CalibrationPoints*> judge;
  for (const SpeedData& s : speeds)
    judge.push_back(s.validation.size() > 0 ? &s.validation : &s.fit);
  std::size_t n_judge = 0;
  for (const auto* j : judge) n_judge += j->size();
  if (n_judge == 0) return MakeError(ErrorCode::kInvalidArgument, "uncertainty: no points");

  // Per judging point: running sums of alpha, beta, speed over the draws (Welford).
  std::vector<std::array<double, 3>> mean(n_judge, {0.0, 0.0, 0.0}), m2(n_judge, {0.0, 0.0, 0.0});
  std::vector<int> count(n_judge, 0);
  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double acc = options.transducer_sigma_pa;
  for (int d = 0; d < options.draws; ++d) {
    if (!ReportProgress(progress, static_cast<double>(d) / options.draws, "uncertainty")) {
      return MakeError(ErrorCode::kCancelled, "uncertainty cancelled");
    }
    std::vector<SpeedData> perturbed = speeds;
    for (std::size_t k = 0; k < perturbed.size(); ++k) {
      CalibrationPoints& f = perturbed[k].fit;
      for (std::size_t i = 0; i < f.size(); ++i) {
        const PointScatter s =
            k < scatter.size() && i < scatter[k].size() ? scatter[k][i] : PointScatter{};
        auto draw = [&](double sem) { return std::hypot(sem, acc) * gauss(rng); };
        f.centre[i] += draw(s[0]);
        f.right[i] += draw(s[1]);
        f.left[i] += draw(s[2]);
        f.down[i] += draw(s[3]);
        f.up[i] += draw(s[4]);
        f.total_pressure[i] += draw(s[5]);
      }
    }
    FitOptions o = fit_options;
    o.gate = AcceptanceGate{};  // a draw is judged by its spread, not by the gate
    auto fit = FitProbeCalibration(probe, perturbed, o);
    if (!fit) return std::unexpected(fit.error());
    std::size_t at = 0;
    for (const CalibrationPoints* j : judge) {
      auto sol = ApplyCalibration(fit->calibration, j->Series());
      if (!sol) return std::unexpected(sol.error());
      for (std::size_t i = 0; i < j->size(); ++i, ++at) {
        const std::array<double, 3> x = {sol->alpha_deg[i], sol->beta_deg[i], sol->speed[i]};
        if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2])) continue;
        const int n = ++count[at];
        for (int c = 0; c < 3; ++c) {
          const double delta = x[c] - mean[at][c];
          mean[at][c] += delta / n;
          m2[at][c] += delta * (x[c] - mean[at][c]);
        }
      }
    }
  }
  UncertaintyMap map;
  map.draws = options.draws;
  map.seed = options.seed;
  map.transducer_sigma_pa = acc;
  std::size_t at = 0;
  for (const CalibrationPoints* j : judge) {
    for (std::size_t i = 0; i < j->size(); ++i, ++at) {
      if (count[at] < 2) continue;
      const double n1 = count[at] - 1.0;
      UncertaintyPoint p;
      p.alpha_deg = j->alpha_deg[i];
      p.beta_deg = j->beta_deg[i];
      p.sigma_alpha_deg = std::sqrt(m2[at][0] / n1);
      p.sigma_beta_deg = std::sqrt(m2[at][1] / n1);
      p.sigma_speed_rel = std::sqrt(m2[at][2] / n1) / std::abs(mean[at][2]);
      map.points.push_back(p);
    }
  }
  SummariseUncertainty(map);
  return map;
}

}  // namespace probecal::calibration
