// probecal apply: apply a calibration file to a table of hole pressures (docs/apply-input.md) and
// write alpha, beta, q, Ps, P0, |U|, u, v, w per row.
#include <QCommandLineParser>

#include <cstdio>

#include "cli_support.hpp"
#include "commands.hpp"
#include "probecal/calibration/calibration_file.hpp"
#include "probecal/calibration/pressure_table.hpp"
#include "probecal/core/apply_calibration.hpp"
#include "probecal/core/delimited_text.hpp"
#include "probecal/core/file_io.hpp"

namespace probecal::app {
namespace {

Result<std::optional<double>> OptionalNumber(const QCommandLineParser& p, const QString& name) {
  if (!p.isSet(name)) return std::optional<double>{};
  const auto v = text::ParseDouble(p.value(name).toStdString());
  if (!v || !std::isfinite(*v)) {
    return MakeError(
        ErrorCode::kInvalidArgument,
        "--" + name.toStdString() + ": '" + p.value(name).toStdString() + "' is not a number");
  }
  return std::optional<double>(*v);
}

}  // namespace

int RunApply(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      QStringLiteral("Apply a probe calibration to hole pressures. Input columns P1..P5[unit] "
                     "(required), Pref[unit], T[C|K], RH[%] (optional); other columns are "
                     "copied. See docs/apply-input.md."));
  parser.addOption({QStringLiteral("calibration"), QStringLiteral("Calibration file (JSON)."),
                    QStringLiteral("CAL.json")});
  parser.addOption({QStringLiteral("input"), QStringLiteral("Pressure table (CSV)."),
                    QStringLiteral("PRESSURES.csv")});
  parser.addOption({{QStringLiteral("o"), QStringLiteral("output")},
                    QStringLiteral("Output table (CSV)."),
                    QStringLiteral("OUT.csv")});
  parser.addOption({QStringLiteral("reference-pressure-pa"),
                    QStringLiteral("Absolute pressure of the transducer reference when the input "
                                   "has no Pref column."),
                    QStringLiteral("Pa")});
  parser.addOption({QStringLiteral("temperature-k"),
                    QStringLiteral("Static air temperature when the input has no T column."),
                    QStringLiteral("K")});
  parser.addOption({QStringLiteral("rh-pct"),
                    QStringLiteral("Relative humidity when the input has no RH column."),
                    QStringLiteral("%")});
  int code = 0;
  if (!ParseOrExplain(parser, arguments, code)) return code;
  const std::string cal_path = PathValue(parser, QStringLiteral("calibration"));
  const std::string in_path = PathValue(parser, QStringLiteral("input"));
  const std::string out_path = PathValue(parser, QStringLiteral("output"));
  if (cal_path.empty() || in_path.empty() || out_path.empty()) {
    return FailUsage("apply", QStringLiteral("--calibration, --input and -o are all required"));
  }
  if (int rc = RefuseOutput("apply", out_path, {cal_path, in_path}); rc != 0) return rc;
  ApplyOptions options;
  for (auto [slot, name] :
       {std::pair{&options.ambient.reference_pressure_pa, QStringLiteral("reference-pressure-pa")},
        std::pair{&options.ambient.temperature_k, QStringLiteral("temperature-k")},
        std::pair{&options.ambient.relative_humidity_pct, QStringLiteral("rh-pct")}}) {
    auto v = OptionalNumber(parser, name);
    if (!v) return Fail("apply", v.error());
    *slot = *v;
  }
  // Bounds of any air a probe is calibrated or flown in, with room to spare.
  if (options.ambient.temperature_k &&
      !(*options.ambient.temperature_k > 0.0 && *options.ambient.temperature_k <= 1000.0)) {
    return FailUsage("apply", QStringLiteral("--temperature-k must lie in (0, 1000]"));
  }
  if (options.ambient.reference_pressure_pa && !(*options.ambient.reference_pressure_pa > 0.0 &&
                                                 *options.ambient.reference_pressure_pa <= 1.5e6)) {
    return FailUsage("apply", QStringLiteral("--reference-pressure-pa must lie in (0, 1.5e6]"));
  }
  if (options.ambient.relative_humidity_pct && !(*options.ambient.relative_humidity_pct >= 0.0 &&
                                                 *options.ambient.relative_humidity_pct <= 100.0)) {
    return FailUsage("apply", QStringLiteral("--rh-pct must lie in [0, 100]"));
  }

  auto doc = calibration::ReadCalibrationFile(cal_path);
  if (!doc) return Fail("apply", doc.error());
  // A regular file's start is looked at first: a file that is one huge line is refused before
  // it is read (a FIFO's bytes could be read only once, so it is not peeked at).
  if (std::error_code ec; std::filesystem::is_regular_file(in_path, ec)) {
    auto head = ReadFilePrefix(in_path, calibration::kMaxTableHeaderBytes + 1);
    if (!head) return Fail("apply", head.error());
    if (auto ok = calibration::CheckFirstLineLength(*head, in_path); !ok) {
      return Fail("apply", ok.error());
    }
  }
  auto bytes = ReadFileBytes(in_path);
  if (!bytes) return Fail("apply", bytes.error());
  auto table = calibration::ParsePressureTable(*bytes, in_path);
  if (!table) return Fail("apply", table.error());
  const ProbeCalibration& cal = doc->calibration;
  ApplySummary summary;
  auto flow =
      ApplyCalibration(cal, calibration::SeriesFor(*table, cal.probe.ports), options, &summary);
  if (!flow) return Fail("apply", flow.error());
  if (auto ok = WriteFileAtomically(out_path, calibration::FormatFlowTable(*table, *flow)); !ok) {
    return Fail("apply", ok.error(), kExitFailure);
  }
  std::fprintf(
      stderr,
      "probecal apply: %zu rows -> %s (flags: %zu low denominator, %zu outside "
      "calibrated cone, %zu outside calibrated speeds, %zu unresolved: not finite, or a hole or "
      "the static pressure at or below vacuum)\n",
      summary.samples, out_path.c_str(), summary.low_denominator, summary.outside_cone,
      summary.outside_speed, summary.invalid);
  return kExitOk;
}

}  // namespace probecal::app
