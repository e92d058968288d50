// probecal log info FILE [--json]: message types, counts, rates, time span and the decoder's
// recoveries of an ArduPilot DataFlash or PX4 ULog log.
// probecal log export FILE --messages ATT,GPS,... -o OUT.csv: one merged CSV of scaled values,
// a column per field (logs/log_export.hpp).
#include <QCommandLineParser>

#include <cstdio>

#include "cli_support.hpp"
#include "commands.hpp"
#include "probecal/core/file_io.hpp"
#include "probecal/core/flight/log_file.hpp"
#include "probecal/core/logs/log_export.hpp"
#include "probecal/core/logs/log_summary.hpp"

namespace probecal::app {
namespace {

// Takes the FILE out of the arguments (the option parser of the commands takes no positional
// arguments): the first argument after the subcommand that is not an option or its value.
QString TakeFile(QStringList& arguments) {
  for (int i = 1; i < arguments.size(); ++i) {
    if (arguments[i].startsWith(QLatin1Char('-'))) {
      if (arguments[i] == QStringLiteral("--messages") || arguments[i] == QStringLiteral("-o") ||
          arguments[i] == QStringLiteral("--output")) {
        ++i;  // skip the option's value
      }
      continue;
    }
    return arguments.takeAt(i);
  }
  return {};
}

int RunInfo(QStringList arguments) {
  const QString file = TakeFile(arguments);
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral(
      "Message types, counts, rates and time span of a DataFlash (.bin) or ULog (.ulg) log."));
  parser.addOption({QStringLiteral("json"), QStringLiteral("Print JSON instead of a table.")});
  int code = 0;
  if (!ParseOrExplain(parser, arguments, code)) return code;
  if (file.isEmpty()) return FailUsage("log info", QStringLiteral("give the log FILE"));
  const std::string path = PathBytes(file);
  auto log = flight::ReadFlightLogFile(path);
  if (!log) return Fail("log info", log.error());
  if (auto ok = logs::CheckLogUsable(*log); !ok) return Fail("log info", ok.error().At(path));
  for (const std::string& w : logs::DamageWarnings(log->diagnostics)) {
    std::fprintf(stderr, "probecal log info: warning: %s: %s\n", path.c_str(), w.c_str());
  }
  const logs::LogSummary summary = logs::SummariseLog(*log);
  if (parser.isSet(QStringLiteral("json"))) {
    nlohmann::json j = logs::SummaryToJson(summary);
    j["file"] = path;
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("%s (%s)\n%s", path.c_str(), summary.format.c_str(),
                logs::FormatLogSummary(summary).c_str());
  }
  return kExitOk;
}

int RunExport(QStringList arguments) {
  const QString file = TakeFile(arguments);
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral(
      "Export messages of a DataFlash or ULog log as one merged CSV (scaled values, a column per "
      "field, rows at the union of the messages' time stamps)."));
  parser.addOption(
      {QStringLiteral("messages"),
       QStringLiteral("Comma-separated message names (GPS, GPS[1], vehicle_attitude)."),
       QStringLiteral("LIST")});
  parser.addOption({{QStringLiteral("o"), QStringLiteral("output")},
                    QStringLiteral("Output CSV."),
                    QStringLiteral("OUT.csv")});
  int code = 0;
  if (!ParseOrExplain(parser, arguments, code)) return code;
  if (file.isEmpty() || !parser.isSet(QStringLiteral("messages")) ||
      !parser.isSet(QStringLiteral("output"))) {
    return FailUsage("log export", QStringLiteral("give FILE, --messages and -o"));
  }
  const std::string path = PathBytes(file);
  const std::string out = PathValue(parser, QStringLiteral("output"));
  if (int rc = RefuseOutput("log export", out, {path}); rc != 0) return rc;
  std::vector<std::string> names;
  for (const QString& m :
       parser.value(QStringLiteral("messages")).split(QLatin1Char(','), Qt::SkipEmptyParts)) {
    names.push_back(m.trimmed().toStdString());
  }
  auto log = flight::ReadFlightLogFile(path);
  if (!log) return Fail("log export", log.error());
  if (auto ok = logs::CheckLogUsable(*log); !ok) return Fail("log export", ok.error().At(path));
  for (const std::string& w : logs::DamageWarnings(log->diagnostics)) {
    std::fprintf(stderr, "probecal log export: warning: %s: %s\n", path.c_str(), w.c_str());
  }
  auto csv = logs::ExportMergedCsv(*log, names);
  if (!csv) return Fail("log export", csv.error().At(path));
  if (auto ok = WriteFileAtomically(out, *csv); !ok)
    return Fail("log export", ok.error(), kExitFailure);
  std::fprintf(stderr, "probecal log export: %zu messages -> %s (%zu bytes)\n", names.size(),
               out.c_str(), csv->size());
  return kExitOk;
}

}  // namespace

int RunLog(const QStringList& arguments) {
  const QString sub = arguments.size() > 1 ? arguments[1] : QString();
  const QStringList rest = arguments.mid(1);
  if (sub == QStringLiteral("info")) return RunInfo(rest);
  if (sub == QStringLiteral("export")) return RunExport(rest);
  std::fprintf(stderr,
               "usage: probecal log info FILE [--json]\n"
               "       probecal log export FILE --messages ATT,GPS,... -o OUT.csv\n");
  return sub.isEmpty() || sub == QStringLiteral("--help") ? kExitOk : kExitBadInput;
}

}  // namespace probecal::app
