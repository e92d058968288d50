// probecal step-response: the frequency response (natural frequency, damping, delay) of a probe's
// pressure chain from a step test. Reads a step-response CSV (docs/frequency-response.md) and fits
// the second-order model, or, with --simulate FN,ZETA, runs the simulator step test: writes a
// synthetic record (-o) and fits exactly what was written, reporting the recovery errors.
#include <QCommandLineParser>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>

#include "cli_support.hpp"
#include "commands.hpp"
#include "probecal/core/file_io.hpp"
#include "probecal/core/step_response_file.hpp"
#include "probecal/core/step_response_fit.hpp"
#include "store_support.hpp"

namespace probecal::app {
namespace {

constexpr const char* kCommand = "step-response";
constexpr double kPreTriggerS = 0.02;  // simulated record before the input step

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

struct Simulation {
  StepResponseParams truth;
  double rate_hz = 5000.0;
  double noise_pa = 0.5;
  std::uint64_t seed = 1;
  double duration_s = 0.0;
};

// A number option: absent gives `fallback`; present must parse and satisfy `ok`.
Result<double> NumberOption(const QCommandLineParser& parser, const char* name, double fallback,
                            bool (*ok)(double), const char* rule) {
  const QString key = QString::fromLatin1(name);
  if (!parser.isSet(key)) return fallback;
  bool parsed = false;
  const double v = parser.value(key).toDouble(&parsed);
  if (!parsed || !std::isfinite(v) || !ok(v)) {
    return MakeError(ErrorCode::kInvalidArgument, std::string("--") + name + " must be " + rule);
  }
  return v;
}

// Long enough for ten of the slowest time constants after the onset (at least 0.1 s in all).
double DefaultDuration(const StepResponseParams& p) {
  const double wn = 2.0 * std::numbers::pi * p.natural_frequency_hz;
  const double z = p.damping_ratio;
  const double slowest = z < 1.0 ? z * wn : wn / (z + std::sqrt(z * z - 1.0));
  const double d = kPreTriggerS + std::max(p.delay_s, 0.0) + 10.0 / slowest;
  return std::max(0.1, std::ceil(d * 100.0) / 100.0);
}

void PrintReport(const StepResponseFit& fit, const std::optional<Simulation>& sim) {
  const FrequencyResponse& r = fit.response;
  const StepResponseParams& p = fit.params;
  const StepResponseParams& s = fit.sigma;
  std::printf("step response  %s  column %s  %zu samples at %s Hz\n", r.source.c_str(),
              r.column.c_str(), fit.samples, Fixed(fit.sample_rate_hz, 1).c_str());
  std::printf("  natural frequency  %10s +- %s Hz\n", Fixed(p.natural_frequency_hz, 3).c_str(),
              Fixed(s.natural_frequency_hz, 3).c_str());
  std::printf("  damping ratio      %10s +- %s\n", Fixed(p.damping_ratio, 4).c_str(),
              Fixed(s.damping_ratio, 4).c_str());
  std::printf("  delay              %10s +- %s ms\n", Fixed(1e3 * p.delay_s, 4).c_str(),
              Fixed(1e3 * s.delay_s, 4).c_str());
  std::printf("  step               %10s +- %s Pa (from %s Pa)\n", Fixed(p.step, 3).c_str(),
              Fixed(s.step, 3).c_str(), Fixed(p.initial_level, 3).c_str());
  if (std::isfinite(r.gain)) {
    std::printf("  gain               %10s +- %s\n", Fixed(r.gain, 5).c_str(),
                Fixed(r.gain_sigma, 5).c_str());
  }
  std::printf("  -3 dB bandwidth    %10s Hz\n", Fixed(r.bandwidth_hz, 2).c_str());
  std::printf("  rms residual       %10s Pa (noise estimate %s Pa)\n",
              Fixed(fit.rms_residual, 4).c_str(), Fixed(fit.noise_estimate, 4).c_str());
  std::printf("  solver             %s after %d iterations (%d starts): %s\n",
              fit.solver.converged ? "converged" : "NOT converged", fit.solver.iterations,
              fit.solver.starts, fit.solver.message.c_str());
  if (sim) {
    const StepResponseParams& t = sim->truth;
    std::printf(
        "simulated fn %s Hz, zeta %s, delay %s ms: errors fn %+.3f %%, zeta %+.3f %%, "
        "delay %+.2f us\n",
        Fixed(t.natural_frequency_hz, 3).c_str(), Fixed(t.damping_ratio, 4).c_str(),
        Fixed(1e3 * t.delay_s, 4).c_str(),
        100.0 * (p.natural_frequency_hz / t.natural_frequency_hz - 1.0),
        100.0 * (p.damping_ratio / t.damping_ratio - 1.0), 1e6 * (p.delay_s - t.delay_s));
  }
  for (const auto& w : fit.warnings) std::printf("warning: %s\n", w.c_str());
}

nlohmann::json ReportJson(const StepResponseFit& fit, const std::optional<Simulation>& sim,
                          const std::string& written) {
  const FrequencyResponse& r = fit.response;
  const StepResponseParams& p = fit.params;
  const StepResponseParams& s = fit.sigma;
  nlohmann::json j = {
      {"source", r.source},
      {"column", r.column},
      {"samples", fit.samples},
      {"sample_rate_hz", Num(fit.sample_rate_hz)},
      {"natural_frequency_hz", Num(p.natural_frequency_hz)},
      {"natural_frequency_sigma_hz", Num(s.natural_frequency_hz)},
      {"damping_ratio", Num(p.damping_ratio)},
      {"damping_ratio_sigma", Num(s.damping_ratio)},
      {"delay_s", Num(p.delay_s)},
      {"delay_sigma_s", Num(s.delay_s)},
      {"initial_level_pa", Num(p.initial_level)},
      {"initial_level_sigma_pa", Num(s.initial_level)},
      {"step_pa", Num(p.step)},
      {"step_sigma_pa", Num(s.step)},
      {"gain", Num(r.gain)},
      {"gain_sigma", Num(r.gain_sigma)},
      {"bandwidth_hz", Num(r.bandwidth_hz)},
      {"rms_residual_pa", Num(fit.rms_residual)},
      {"noise_estimate_pa", Num(fit.noise_estimate)},
      {"solver",
       {{"converged", fit.solver.converged},
        {"iterations", fit.solver.iterations},
        {"starts", fit.solver.starts},
        {"initial_cost", Num(fit.solver.initial_cost)},
        {"final_cost", Num(fit.solver.final_cost)},
        {"message", fit.solver.message}}},
      {"warnings", fit.warnings},
  };
  if (sim) {
    const StepResponseParams& t = sim->truth;
    j["simulated"] = {{"natural_frequency_hz", t.natural_frequency_hz},
                      {"damping_ratio", t.damping_ratio},
                      {"delay_s", t.delay_s},
                      {"step_pa", t.step},
                      {"rate_hz", sim->rate_hz},
                      {"noise_pa", sim->noise_pa},
                      {"seed", sim->seed},
                      {"duration_s", sim->duration_s}};
  }
  if (!written.empty()) j["written"] = written;
  return j;
}

}  // namespace

int RunStepResponse(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral(
      "Natural frequency, damping ratio and delay of a pressure chain (tube + transducer) from a "
      "step test: FILE is a CSV with time[s] (0 = the input step) and a pressure column, or "
      "--simulate FN_HZ,ZETA writes a synthetic step test (-o) and fits it."));
  parser.addPositionalArgument(QStringLiteral("FILE"), QStringLiteral("Step-response CSV."));
  parser.addOption({QStringLiteral("column"),
                    QStringLiteral("Pressure column to fit (needed when there are several)."),
                    QStringLiteral("NAME")});
  parser.addOption({QStringLiteral("json"), QStringLiteral("Print a JSON summary to stdout.")});
  parser.addOption({QStringLiteral("step-time"),
                    QStringLiteral("Instant of the input step in the file's time base (0)."),
                    QStringLiteral("S")});
  parser.addOption({QStringLiteral("nominal-step"),
                    QStringLiteral("Input step size; the gain is fitted step / this."),
                    QStringLiteral("PA")});
  parser.addOption({QStringLiteral("simulate"),
                    QStringLiteral("Simulator step test of a second-order chain."),
                    QStringLiteral("FN_HZ,ZETA")});
  parser.addOption({QStringLiteral("rate"), QStringLiteral("Simulated sample rate (5000)."),
                    QStringLiteral("HZ")});
  parser.addOption({QStringLiteral("noise"), QStringLiteral("Simulated noise rms (0.5)."),
                    QStringLiteral("PA")});
  parser.addOption(
      {QStringLiteral("seed"), QStringLiteral("Simulated noise seed (1)."), QStringLiteral("N")});
  parser.addOption(
      {QStringLiteral("step"), QStringLiteral("Simulated step size (250)."), QStringLiteral("PA")});
  parser.addOption(
      {QStringLiteral("delay"), QStringLiteral("Simulated delay (0.002)."), QStringLiteral("S")});
  parser.addOption({QStringLiteral("duration"),
                    QStringLiteral("Simulated record length (default: 10 settling times)."),
                    QStringLiteral("S")});
  parser.addOption({{QStringLiteral("o"), QStringLiteral("output")},
                    QStringLiteral("With --simulate: write the synthetic record to this CSV."),
                    QStringLiteral("FILE.csv")});
  parser.addOption({QStringLiteral("probe"),
                    QStringLiteral("Store the result with this library probe."),
                    QStringLiteral("NAME")});
  AddDbOption(parser);
  parser.addHelpOption();
  QStringList argv = arguments;
  argv[0] = QStringLiteral("probecal ") + QString::fromLatin1(kCommand);
  if (!parser.parse(argv)) return FailUsage(kCommand, parser.errorText());
  if (parser.isSet(QStringLiteral("help"))) {
    std::fputs(qPrintable(parser.helpText()), stdout);
    return kExitOk;
  }
  const QStringList files = parser.positionalArguments();
  const bool simulate = parser.isSet(QStringLiteral("simulate"));
  if (files.size() > 1) {
    return FailUsage(kCommand, QStringLiteral("unexpected argument '%1'").arg(files[1]));
  }
  if (simulate == !files.isEmpty()) {
    return FailUsage(kCommand, QStringLiteral("give either FILE or --simulate FN_HZ,ZETA"));
  }
  for (const char* only : {"rate", "noise", "seed", "step", "delay", "duration", "output"}) {
    if (!simulate && parser.isSet(QString::fromLatin1(only))) {
      return FailUsage(kCommand, QStringLiteral("--%1 needs --simulate").arg(only));
    }
  }
  if (simulate &&
      (parser.isSet(QStringLiteral("column")) || parser.isSet(QStringLiteral("step-time")))) {
    return FailUsage(kCommand, QStringLiteral("--column and --step-time apply to FILE only"));
  }

  StepFitOptions options;
  auto any = [](double) { return true; };
  auto nonzero = [](double v) { return v != 0.0; };
  auto positive = [](double v) { return v > 0.0; };
  auto nonnegative = [](double v) { return v >= 0.0; };
  auto step_time = NumberOption(parser, "step-time", 0.0, any, "a number of seconds");
  if (!step_time) return Fail(kCommand, step_time.error());
  auto nominal = NumberOption(parser, "nominal-step", std::numeric_limits<double>::quiet_NaN(),
                              nonzero, "a non-zero number");
  if (!nominal) return Fail(kCommand, nominal.error());
  options.nominal_step = *nominal;

  StepRecord record;
  std::optional<Simulation> sim;
  std::string written;
  if (simulate) {
    auto fz = ParseNumberList(parser.value(QStringLiteral("simulate")), "--simulate");
    if (!fz) return Fail(kCommand, fz.error());
    if (fz->size() != 2 || !((*fz)[0] > 0.0) || !((*fz)[1] > 0.0)) {
      return FailUsage(kCommand, QStringLiteral("--simulate takes FN_HZ,ZETA, both > 0"));
    }
    Simulation s;
    s.truth.natural_frequency_hz = (*fz)[0];
    s.truth.damping_ratio = (*fz)[1];
    s.truth.initial_level = 0.0;
    auto rate = NumberOption(parser, "rate", 5000.0, positive, "> 0");
    auto noise = NumberOption(parser, "noise", 0.5, nonnegative, ">= 0");
    auto step = NumberOption(parser, "step", 250.0, nonzero, "a non-zero number");
    auto delay = NumberOption(parser, "delay", 0.002, nonnegative, ">= 0");
    for (const auto* v : {&rate, &noise, &step, &delay}) {
      if (!*v) return Fail(kCommand, v->error());
    }
    s.rate_hz = *rate;
    s.noise_pa = *noise;
    s.truth.step = *step;
    s.truth.delay_s = *delay;
    auto duration = NumberOption(parser, "duration", DefaultDuration(s.truth), positive, "> 0");
    if (!duration) return Fail(kCommand, duration.error());
    s.duration_s = *duration;
    if (parser.isSet(QStringLiteral("seed"))) {
      bool ok = false;
      s.seed = parser.value(QStringLiteral("seed")).toULongLong(&ok);
      if (!ok) return FailUsage(kCommand, QStringLiteral("--seed must be a non-negative integer"));
    }
    // A record this machine can hold and fit: at most 10 million samples (--rate 1e9 asked for
    // 3 GB before, issue 17), and rates a pressure chain is sampled at.
    if (!(s.rate_hz <= 1e7)) {
      return FailUsage(kCommand, QStringLiteral("--rate must lie in (0, 1e7] Hz"));
    }
    if (!(s.duration_s <= 3600.0) || s.rate_hz * (s.duration_s + kPreTriggerS) > 1e7) {
      return FailUsage(kCommand,
                       QStringLiteral("--duration times --rate must stay within 10 million "
                                      "samples (and --duration within 3600 s)"));
    }
    written = PathValue(parser, QStringLiteral("output"));
    if (int rc = RefuseOutput(kCommand, written, {}); rc != 0) return rc;
    auto simulated =
        SimulateStepResponse(s.truth, s.rate_hz, s.duration_s, kPreTriggerS, s.noise_pa, s.seed);
    if (!simulated) return Fail(kCommand, simulated.error());
    const std::string comment = "synthetic step response, generated by probecal " PROBECAL_VERSION
                                " (second-order simulator, no measurement)\n"
                                "command: probecal " +
                                arguments.join(QLatin1Char(' ')).toStdString() +
                                "\n"
                                "time 0 is the input step";
    const std::string csv = FormatStepResponseCsv(*simulated, comment);
    // Fit exactly what is written (values rounded to 1e-4 Pa), not the unrounded record.
    auto parsed = ParseStepResponseCsv(csv, "simulator");
    if (!parsed) return Fail(kCommand, parsed.error(), kExitFailure);
    record = std::move(*parsed);
    if (!written.empty()) {
      if (auto ok = WriteFileAtomically(written, csv); !ok) {
        return Fail(kCommand, ok.error(), kExitFailure);
      }
      record.source = written;
    }
    if (!std::isfinite(options.nominal_step)) options.nominal_step = s.truth.step;
    sim = s;
  } else {
    auto read = ReadStepResponseFile(PathBytes(files[0]),
                                     parser.value(QStringLiteral("column")).toStdString());
    if (!read) return Fail(kCommand, read.error());
    record = std::move(*read);
    record.step_time_s = *step_time;
  }

  auto fit = FitStepRecord(record, options);
  if (!fit) return Fail(kCommand, fit.error());
  if (parser.isSet(QStringLiteral("json"))) {
    std::fputs((ReportJson(*fit, sim, written).dump(2) + "\n").c_str(), stdout);
  } else {
    PrintReport(*fit, sim);
    if (!written.empty()) std::printf("record written to %s\n", written.c_str());
  }
  if (!fit->solver.converged) {
    return Fail(kCommand,
                Error{ErrorCode::kNumerical, "the fit did not converge to a trustworthy result",
                      record.source, 0, -1},
                kExitFailure);
  }
  if (parser.isSet(QStringLiteral("probe"))) {  // only a trustworthy fit is stored
    auto store = OpenStore(parser);
    if (!store) return Fail(kCommand, store.error());
    auto probe = store->FindProbe(parser.value(QStringLiteral("probe")).toStdString());
    if (!probe) return Fail(kCommand, probe.error());
    if (auto ok = store->SaveFrequencyResponse(probe->id, fit->response); !ok) {
      return Fail(kCommand, ok.error(), kExitFailure);
    }
    std::fprintf(parser.isSet(QStringLiteral("json")) ? stderr : stdout, "stored with probe %s\n",
                 probe->name.c_str());
  }
  return kExitOk;
}

}  // namespace probecal::app
