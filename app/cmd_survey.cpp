// probecal survey: fit every PCF file below a folder and print the per-file validation table with
// fleet statistics against limits; or, with --train-mach/--test-mach, judge multi-speed
// calibrations on a speed they were not fitted at.
#include <QCommandLineParser>

#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "commands.hpp"
#include "fit_options.hpp"
#include "probecal/calibration/survey.hpp"
#include "probecal/core/delimited_text.hpp"

namespace probecal::app {
namespace {

nlohmann::json Stats(const ErrorStats& s) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  return {{"rmse", num(s.rmse)}, {"max", num(s.max_abs)}, {"p95", num(s.p95_abs)}, {"n", s.n}};
}

void PrintJson(const calibration::Survey& s) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& r : s.rows) {
    rows.push_back({{"source", r.source},
                    {"serial", r.serial},
                    {"mach_nominal", r.mach_nominal},
                    {"n_fit", r.n_fit},
                    {"n_validation", r.n_validation},
                    {"orders", r.orders},
                    {"methods", MethodsToText(r.methods)},
                    {"flagged_fit_points", r.flagged_fit},
                    {"flagged_validation_points", r.flagged_validation},
                    {"alpha_deg", Stats(r.alpha_deg)},
                    {"beta_deg", Stats(r.beta_deg)},
                    {"q_rel", Stats(r.q_rel)},
                    {"without_flagged",
                     {{"alpha_deg", Stats(r.alpha_deg_clean)},
                      {"beta_deg", Stats(r.beta_deg_clean)},
                      {"q_rel", Stats(r.q_rel_clean)}}}});
  }
  const auto& m = s.summary;
  nlohmann::json j = {{"files", rows},
                      {"summary",
                       {{"files", m.files},
                        {"median_alpha_rmse_deg", m.median_alpha_rmse},
                        {"median_beta_rmse_deg", m.median_beta_rmse},
                        {"median_q_rel_rmse", m.median_q_rel_rmse},
                        {"max_alpha_rmse_deg", m.max_alpha_rmse},
                        {"max_beta_rmse_deg", m.max_beta_rmse},
                        {"max_q_rel_rmse", m.max_q_rel_rmse},
                        {"alpha_within_quantile_limit", m.alpha_within_quantile_limit},
                        {"beta_within_quantile_limit", m.beta_within_quantile_limit},
                        {"passed", m.passed},
                        {"failures", m.failures}}}};
  std::fputs((j.dump(2) + "\n").c_str(), stdout);
}

void PrintTable(const calibration::Survey& s, const calibration::SurveyLimits& l, bool multi) {
  std::printf("%-26s %6s %5s %5s  %-6s %-6s %7s %8s %8s %8s %8s %8s\n", "file", "Mach", "n_fit",
              "n_val", "orders", "method", "flagged", "a_rmse", "b_rmse", "a_max", "b_max",
              "q_rmse%");
  for (const auto& r : s.rows) {
    const std::string name = std::filesystem::path(r.source).filename().string();
    const std::string orders = std::to_string(r.orders[0]) + "" + std::to_string(r.orders[1]) +
                               std::to_string(r.orders[2]) + std::to_string(r.orders[3]);
    std::string methods;  // p = polynomial, l = local, per output
    for (SurfaceMethod m : r.methods) methods += m == SurfaceMethod::kLocal ? 'l' : 'p';
    const std::string flagged =
        std::to_string(r.flagged_fit) + "/" + std::to_string(r.flagged_validation);
    std::printf("%-26s %6s %5zu %5zu  %-6s %-6s %7s %8s %8s %8s %8s %8s\n", name.c_str(),
                Fixed(r.mach_nominal, 2).c_str(), r.n_fit, r.n_validation, orders.c_str(),
                methods.c_str(), flagged.c_str(), Fixed(r.alpha_deg.rmse, 4).c_str(),
                Fixed(r.beta_deg.rmse, 4).c_str(), Fixed(r.alpha_deg.max_abs, 4).c_str(),
                Fixed(r.beta_deg.max_abs, 4).c_str(), Fixed(100 * r.q_rel.rmse, 3).c_str());
  }
  const auto& m = s.summary;
  std::printf("%zu %s\n", m.files,
              multi ? "probes (multi-speed, judged at the test Mach)" : "files");
  std::printf("median RMSE  alpha %s deg  beta %s deg  q %s %%   (limits %s deg, %s %%)\n",
              Fixed(m.median_alpha_rmse, 4).c_str(), Fixed(m.median_beta_rmse, 4).c_str(),
              Fixed(100 * m.median_q_rel_rmse, 3).c_str(),
              Fixed(l.median_angle_rmse_deg, 3).c_str(),
              Fixed(100 * l.median_q_rel_rmse, 3).c_str());
  if (!multi) {
    std::printf("files with RMSE <= %s deg  alpha %zu  beta %zu   (need %s of %zu)\n",
                Fixed(l.quantile_angle_rmse_deg, 3).c_str(), m.alpha_within_quantile_limit,
                m.beta_within_quantile_limit, Fixed(100 * l.quantile, 0).c_str(), m.files);
    std::printf("worst RMSE   alpha %s deg  beta %s deg  q %s %%   (limits %s deg, %s %%)\n",
                Fixed(m.max_alpha_rmse, 4).c_str(), Fixed(m.max_beta_rmse, 4).c_str(),
                Fixed(100 * m.max_q_rel_rmse, 3).c_str(), Fixed(l.max_angle_rmse_deg, 3).c_str(),
                Fixed(100 * l.max_q_rel_rmse, 3).c_str());
  }
  std::printf("%s\n", m.passed ? "PASSED" : "FAILED");
  for (const auto& f : m.failures) std::printf("  %s\n", f.c_str());
}

}  // namespace

int RunSurvey(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      QStringLiteral("Fit and validate every PCF file below a folder and judge the fleet against "
                     "limits (exit code 3 when missed)."));
  parser.addOption({QStringLiteral("pcf-dir"),
                    QStringLiteral("Folder searched recursively for "
                                   "*.csv / *.pcf."),
                    QStringLiteral("DIR")});
  parser.addOption(
      {QStringLiteral("train-mach"),
       QStringLiteral("Multi-speed mode: nominal Mach numbers to fit, e.g. 0.10,0.20."),
       QStringLiteral("list")});
  parser.addOption({QStringLiteral("test-mach"),
                    QStringLiteral("Multi-speed mode: nominal Mach judged, e.g. 0.15."),
                    QStringLiteral("M")});
  parser.addOption({QStringLiteral("median-angle-limit"),
                    QStringLiteral("Median angle RMSE limit."), QStringLiteral("deg"),
                    QStringLiteral("0.035")});
  parser.addOption({QStringLiteral("quantile-angle-limit"),
                    QStringLiteral("Angle RMSE limit met by 95 % of files."), QStringLiteral("deg"),
                    QStringLiteral("0.12")});
  parser.addOption({QStringLiteral("max-angle-limit"),
                    QStringLiteral("Worst-file angle RMSE limit."), QStringLiteral("deg"),
                    QStringLiteral("0.25")});
  parser.addOption({QStringLiteral("median-q-limit"),
                    QStringLiteral("Median q RMSE limit (fraction)."), QStringLiteral("fraction"),
                    QStringLiteral("0.0035")});
  parser.addOption({QStringLiteral("max-q-limit"), QStringLiteral("Worst-file q RMSE limit."),
                    QStringLiteral("fraction"), QStringLiteral("0.007")});
  parser.addOption({QStringLiteral("json"), QStringLiteral("Print JSON instead of the table.")});
  parser.addOption(
      {QStringLiteral("progress"), QStringLiteral("Progress line even without a tty.")});
  AddFitOptions(parser);
  int code = 0;
  if (!ParseOrExplain(parser, arguments, code)) return code;
  if (!parser.isSet(QStringLiteral("pcf-dir"))) {
    return FailUsage("survey", QStringLiteral("--pcf-dir DIR is required"));
  }
  auto options = ReadFitOptions(parser);
  if (!options) return Fail("survey", options.error());
  calibration::SurveyLimits limits;
  for (auto [slot, name] :
       {std::pair{&limits.median_angle_rmse_deg, QStringLiteral("median-angle-limit")},
        std::pair{&limits.quantile_angle_rmse_deg, QStringLiteral("quantile-angle-limit")},
        std::pair{&limits.max_angle_rmse_deg, QStringLiteral("max-angle-limit")},
        std::pair{&limits.median_q_rel_rmse, QStringLiteral("median-q-limit")},
        std::pair{&limits.max_q_rel_rmse, QStringLiteral("max-q-limit")}}) {
    const auto v = text::ParseDouble(parser.value(name).toStdString());
    if (!v || !(*v > 0.0)) return FailUsage("survey", QStringLiteral("--%1 must be > 0").arg(name));
    *slot = *v;
  }
  auto files = calibration::FindPcfFiles(parser.value(QStringLiteral("pcf-dir")).toStdString());
  if (!files) return Fail("survey", files.error());
  const auto progress = StderrProgress(parser.isSet(QStringLiteral("progress")));
  const bool multi =
      parser.isSet(QStringLiteral("train-mach")) || parser.isSet(QStringLiteral("test-mach"));
  Result<calibration::Survey> survey;
  if (multi) {
    if (!parser.isSet(QStringLiteral("train-mach")) || !parser.isSet(QStringLiteral("test-mach"))) {
      return FailUsage("survey", QStringLiteral("--train-mach and --test-mach go together"));
    }
    auto train = ParseNumberList(parser.value(QStringLiteral("train-mach")), "--train-mach");
    auto test = ParseNumberList(parser.value(QStringLiteral("test-mach")), "--test-mach");
    if (!train) return Fail("survey", train.error());
    if (!test || test->size() != 1) {
      return FailUsage("survey", QStringLiteral("--test-mach takes one number"));
    }
    survey =
        calibration::SurveyMultiSpeed(*files, *train, test->front(), *options, limits, progress);
  } else {
    survey = calibration::SurveyFiles(*files, *options, limits, progress);
  }
  if (!survey) return Fail("survey", survey.error());
  if (parser.isSet(QStringLiteral("json"))) {
    PrintJson(*survey);
  } else {
    PrintTable(*survey, limits, multi);
  }
  return survey->summary.passed ? kExitOk : kExitGateFailed;
}

}  // namespace probecal::app
