#include "probecal/calibration/survey.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "probecal/core/statistics.hpp"

namespace probecal::calibration {
namespace {

std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

bool SameMach(double a, double b) { return std::abs(a - b) < 5e-4; }

}  // namespace

Result<std::vector<std::filesystem::path>> FindPcfFiles(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    return std::unexpected(Error{ErrorCode::kIo, "not a directory", dir.string(), 0, -1});
  }
  std::vector<std::filesystem::path> files;
  for (auto it = std::filesystem::recursive_directory_iterator(dir, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    const auto ext = it->path().extension().string();
    if (it->is_regular_file() && (ext == ".csv" || ext == ".pcf" || ext == ".PCF")) {
      files.push_back(it->path());
    }
  }
  if (ec) return std::unexpected(Error{ErrorCode::kIo, ec.message(), dir.string(), 0, -1});
  if (files.empty()) {
    return std::unexpected(Error{ErrorCode::kIo, "no .csv or .pcf files", dir.string(), 0, -1});
  }
  std::ranges::sort(files);
  return files;
}

SurveySummary Summarise(const std::vector<SurveyRow>& rows, const SurveyLimits& l,
                        bool median_only) {
  SurveySummary s;
  s.files = rows.size();
  std::vector<double> a, b, q;
  for (const auto& r : rows) {
    a.push_back(r.alpha_deg.rmse);
    b.push_back(r.beta_deg.rmse);
    q.push_back(r.q_rel.rmse);
  }
  if (rows.empty()) {
    s.passed = false;
    s.failures.push_back("no files surveyed");
    return s;
  }
  s.median_alpha_rmse = stats::Median(a);
  s.median_beta_rmse = stats::Median(b);
  s.median_q_rel_rmse = stats::Median(q);
  // NaN (a file with no resolvable point) counts as the worst possible file.
  auto worst = [](const std::vector<double>& v) {
    double m = 0.0;
    for (double x : v) m = std::isfinite(x) ? std::max(m, x) : INFINITY;
    return m;
  };
  s.max_alpha_rmse = worst(a);
  s.max_beta_rmse = worst(b);
  s.max_q_rel_rmse = worst(q);
  auto within = [&](const std::vector<double>& v) {
    return static_cast<std::size_t>(
        std::ranges::count_if(v, [&](double x) { return x <= l.quantile_angle_rmse_deg; }));
  };
  s.alpha_within_quantile_limit = within(a);
  s.beta_within_quantile_limit = within(b);
  auto fail = [&](bool ok, const std::string& what) {
    if (!ok) {
      s.passed = false;
      s.failures.push_back(what);
    }
  };
  const std::string med = Fixed(l.median_angle_rmse_deg, 3);
  fail(s.median_alpha_rmse <= l.median_angle_rmse_deg,
       "median alpha RMSE " + Fixed(s.median_alpha_rmse, 4) + " deg > " + med);
  fail(s.median_beta_rmse <= l.median_angle_rmse_deg,
       "median beta RMSE " + Fixed(s.median_beta_rmse, 4) + " deg > " + med);
  fail(s.median_q_rel_rmse <= l.median_q_rel_rmse,
       "median q RMSE " + Fixed(100 * s.median_q_rel_rmse, 3) + " % > " +
           Fixed(100 * l.median_q_rel_rmse, 3) + " %");
  if (median_only) return s;
  const auto need =
      static_cast<std::size_t>(std::ceil(l.quantile * static_cast<double>(s.files) - 1e-9));
  for (auto [count, name] : {std::pair{s.alpha_within_quantile_limit, "alpha"},
                             std::pair{s.beta_within_quantile_limit, "beta"}}) {
    fail(count >= need, std::string(name) + " RMSE <= " + Fixed(l.quantile_angle_rmse_deg, 3) +
                            " deg in " + std::to_string(count) + " files, need " +
                            std::to_string(need));
  }
  fail(s.max_alpha_rmse <= l.max_angle_rmse_deg, "worst alpha RMSE " + Fixed(s.max_alpha_rmse, 4) +
                                                     " deg > " + Fixed(l.max_angle_rmse_deg, 3));
  fail(s.max_beta_rmse <= l.max_angle_rmse_deg,
       "worst beta RMSE " + Fixed(s.max_beta_rmse, 4) + " deg > " + Fixed(l.max_angle_rmse_deg, 3));
  fail(s.max_q_rel_rmse <= l.max_q_rel_rmse, "worst q RMSE " + Fixed(100 * s.max_q_rel_rmse, 3) +
                                                 " % > " + Fixed(100 * l.max_q_rel_rmse, 3) + " %");
  return s;
}

Result<Survey> SurveyFiles(const std::vector<std::filesystem::path>& files,
                           const FitOptions& options, const SurveyLimits& limits,
                           const ProgressCallback& progress) {
  Survey out;
  for (std::size_t k = 0; k < files.size(); ++k) {
    if (!ReportProgress(progress, static_cast<double>(k) / static_cast<double>(files.size()),
                        files[k].filename().string())) {
      return MakeError(ErrorCode::kCancelled, "survey cancelled");
    }
    auto pcf = ReadPcfFile(files[k]);
    if (!pcf) return std::unexpected(pcf.error());
    const ProbeDescription probe = ProbeFromPcf(*pcf);
    auto fit = FitProbeCalibration(probe, {SpeedDataFromPcf(*pcf, probe.ports)}, options);
    if (!fit) return std::unexpected(fit.error().At(files[k].string()));
    SurveyRow row;
    row.source = files[k].string();
    row.serial = pcf->serial;
    row.mach_nominal = pcf->mach_nominal;
    row.n_fit = fit->n_fit;
    row.n_validation = fit->n_validation;
    row.orders = fit->speeds.front().orders;
    row.methods = fit->speeds.front().methods;
    for (const SpeedFitReport& r : fit->speeds) {
      row.flagged_fit += r.flagged_fit.size();
      row.flagged_validation += r.flagged_validation.size();
    }
    row.alpha_deg = fit->validation.alpha_deg;
    row.beta_deg = fit->validation.beta_deg;
    row.q_rel = fit->validation.q_rel;
    row.alpha_deg_clean = fit->validation_without_flagged.alpha_deg;
    row.beta_deg_clean = fit->validation_without_flagged.beta_deg;
    row.q_rel_clean = fit->validation_without_flagged.q_rel;
    out.rows.push_back(std::move(row));
  }
  out.summary = Summarise(out.rows, limits, false);
  ReportProgress(progress, 1.0, "done");
  return out;
}

Result<Survey> SurveyMultiSpeed(const std::vector<std::filesystem::path>& files,
                                const std::vector<double>& train_mach, double test_mach,
                                const FitOptions& options, const SurveyLimits& limits,
                                const ProgressCallback& progress) {
  std::map<std::string, std::vector<PcfFile>> by_serial;
  for (const auto& f : files) {
    auto pcf = ReadPcfFile(f);
    if (!pcf) return std::unexpected(pcf.error());
    by_serial[pcf->serial].push_back(std::move(*pcf));
  }
  Survey out;
  std::size_t done = 0;
  for (const auto& [serial, pcfs] : by_serial) {
    if (!ReportProgress(progress,
                        static_cast<double>(done++) / static_cast<double>(by_serial.size()),
                        serial)) {
      return MakeError(ErrorCode::kCancelled, "survey cancelled");
    }
    std::vector<SpeedData> train;
    const PcfFile* test = nullptr;
    const ProbeDescription probe = ProbeFromPcf(pcfs.front());
    for (double m : train_mach) {
      const auto it =
          std::ranges::find_if(pcfs, [&](const PcfFile& p) { return SameMach(p.mach_nominal, m); });
      if (it != pcfs.end()) train.push_back(SpeedDataFromPcf(*it, probe.ports));
    }
    const auto t = std::ranges::find_if(
        pcfs, [&](const PcfFile& p) { return SameMach(p.mach_nominal, test_mach); });
    if (t != pcfs.end()) test = &*t;
    if (train.size() != train_mach.size() || test == nullptr) continue;
    auto fit = FitProbeCalibration(probe, train, options);
    if (!fit) return std::unexpected(fit.error());
    const CalibrationPoints val = SpeedDataFromPcf(*test, probe.ports)
                                      .validation.WithMaxCone(options.validation_max_cone_deg);
    auto rep = ValidateCalibration(fit->calibration, val, options.bin_width_deg);
    if (!rep) return std::unexpected(rep.error());
    SurveyRow row;
    row.source = test->source;
    row.serial = serial;
    row.mach_nominal = test_mach;
    row.n_fit = fit->n_fit;
    row.n_validation = val.size();
    row.orders = fit->speeds.front().orders;
    row.methods = fit->speeds.front().methods;
    for (const SpeedFitReport& r : fit->speeds) {
      row.flagged_fit += r.flagged_fit.size();
      row.flagged_validation += r.flagged_validation.size();
    }
    row.alpha_deg = rep->alpha_deg;
    row.beta_deg = rep->beta_deg;
    row.q_rel = rep->q_rel;
    out.rows.push_back(std::move(row));
  }
  out.summary = Summarise(out.rows, limits, true);
  ReportProgress(progress, 1.0, "done");
  return out;
}

}  // namespace probecal::calibration
