// `probecal report calibration --probe NAME [--version N] -o REPORT.pdf` and `probecal report
// flight --config FLIGHT.json -o REPORT.pdf` (both with [--png PAGE.png [--page N]]): reports
// rendered headless (QT_QPA_PLATFORM=offscreen unless set) with the GUI's plot code. The PDF is
// written through QSaveFile: on any error no file is left.
#include <QApplication>
#include <QCommandLineParser>

#include <cstdio>

#include "cli_support.hpp"
#include "commands.hpp"
#include "flight_support.hpp"
#include "probecal/calibration/calibration_report.hpp"
#include "probecal/calibration/flight_analysis.hpp"
#include "probecal/core/flight/flight_config.hpp"
#include "probecal/ui/calibration_report.hpp"
#include "probecal/ui/flight_report.hpp"
#include "store_support.hpp"

namespace probecal::app {
namespace {

constexpr const char* kReportUsage =
    "usage: probecal report calibration --probe NAME [--version N] -o REPORT.pdf [--db LIB.db]\n"
    "                                   [--png PAGE.png [--page N]]\n"
    "       probecal report flight --config FLIGHT.json -o REPORT.pdf [--no-correct] [--db "
    "LIB.db]\n"
    "                                   [--heights ground|msl|ellipsoid] [--png PAGE.png [--page "
    "N]]\n";

void AddPngOptions(QCommandLineParser& parser) {
  parser.addOption({{QStringLiteral("o"), QStringLiteral("output")},
                    QStringLiteral("The PDF to write."),
                    QStringLiteral("REPORT.pdf")});
  parser.addOption({QStringLiteral("png"), QStringLiteral("Also write one page as PNG."),
                    QStringLiteral("PAGE.png")});
  parser.addOption({QStringLiteral("page"), QStringLiteral("Page for --png (1)."),
                    QStringLiteral("N"), QStringLiteral("1")});
}

// Writes the PDF and, when asked, one page as PNG; returns the exit code.
int WriteReport(const QCommandLineParser& parser, const ui::ReportWriter& report) {
  bool page_ok = false;
  const int page = parser.value(QStringLiteral("page")).toInt(&page_ok);
  if (!page_ok || page < 1) return FailUsage("report", QStringLiteral("--page needs N >= 1"));
  const QString out = parser.value(QStringLiteral("output"));
  if (auto ok = report.writePdf(out); !ok) return Fail("report", ok.error(), kExitFailure);
  if (parser.isSet(QStringLiteral("png"))) {
    if (auto ok = report.writePng(parser.value(QStringLiteral("png")), page - 1); !ok) {
      return Fail("report", ok.error(),
                  ok.error().code == ErrorCode::kInvalidArgument ? kExitBadInput : kExitFailure);
    }
  }
  return kExitOk;
}

int ReportCalibration(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral(
      "PDF report of a library calibration: conditions, grid, coefficient surfaces, validation "
      "table and error maps, uncertainty, provenance."));
  parser.addOption(
      {QStringLiteral("probe"), QStringLiteral("Probe name."), QStringLiteral("NAME")});
  parser.addOption({QStringLiteral("version"), QStringLiteral("Calibration version (latest)."),
                    QStringLiteral("N")});
  AddPngOptions(parser);
  AddDbOption(parser);
  int code = 0;
  if (!ParseOrExplain(parser, arguments, code)) return code;
  for (const char* o : {"probe", "output"}) {
    if (!parser.isSet(QString::fromLatin1(o))) {
      return FailUsage("report", QStringLiteral("--%1 is required").arg(o));
    }
  }
  std::optional<int> version;
  if (parser.isSet(QStringLiteral("version"))) {
    bool ok = false;
    version = parser.value(QStringLiteral("version")).toInt(&ok);
    if (!ok || *version < 1) return FailUsage("report", QStringLiteral("--version needs N >= 1"));
  }
  const std::string db_path = parser.isSet(QStringLiteral("db"))
                                  ? PathValue(parser, QStringLiteral("db"))
                                  : calibration::ProbeStore::DefaultPath().string();
  for (const QString& name : {QStringLiteral("output"), QStringLiteral("png")}) {
    if (int rc = RefuseOutput("report", PathValue(parser, name), {db_path}); rc != 0) return rc;
  }
  auto store = OpenStore(parser);
  if (!store) return Fail("report", store.error());
  auto data = calibration::LoadCalibrationReport(
      *store, parser.value(QStringLiteral("probe")).toStdString(), version);
  if (!data) return Fail("report", data.error());
  auto report = ui::BuildCalibrationReport(*data);
  if (const int written = WriteReport(parser, *report); written != kExitOk) return written;
  std::printf("%s: %d pages (probe %s version %d)\n",
              qPrintable(parser.value(QStringLiteral("output"))), report->pageCount(),
              data->probe.name.c_str(), data->record.version);
  return kExitOk;
}

int ReportFlight(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral(
      "PDF report of a flight: alignment, the bias correction with its uncertainties, wind before "
      "and after, spectra, profiles, ground-reference comparison."));
  parser.addOption({QStringLiteral("config"), QStringLiteral("Flight configuration."),
                    QStringLiteral("FLIGHT.json")});
  parser.addOption({QStringLiteral("no-correct"), QStringLiteral("Skip the bias correction.")});
  parser.addOption({QStringLiteral("heights"),
                    QStringLiteral("Height axis of the profiles: ground (above the site's ground "
                                   "altitude in FLIGHT.json; the ellipsoid when it gives none), "
                                   "msl (with the site's geoid_undulation_m) or ellipsoid "
                                   "(WGS-84, the INS's datum)."),
                    QStringLiteral("ground|msl|ellipsoid"), QStringLiteral("ground")});
  parser.addOption(
      {QStringLiteral("progress"), QStringLiteral("Progress line even without a tty.")});
  AddPngOptions(parser);
  AddDbOption(parser);
  int code = 0;
  if (!ParseOrExplain(parser, arguments, code)) return code;
  for (const char* o : {"config", "output"}) {
    if (!parser.isSet(QString::fromLatin1(o))) {
      return FailUsage("report", QStringLiteral("--%1 is required").arg(o));
    }
  }
  {
    auto config = flight::ReadFlightConfig(PathValue(parser, QStringLiteral("config")));
    if (!config) return Fail("report", config.error());
    for (const QString& name : {QStringLiteral("output"), QStringLiteral("png")}) {
      if (int rc = RefuseOutput("report", PathValue(parser, name), FlightInputs(*config)); rc) {
        return rc;
      }
    }
  }
  calibration::FlightAnalysisOptions options;
  options.correct = !parser.isSet(QStringLiteral("no-correct"));
  const QString heights = parser.value(QStringLiteral("heights"));
  if (heights == QStringLiteral("ground")) {
    options.height_datum = calibration::HeightDatum::kGround;
  } else if (heights == QStringLiteral("msl")) {
    options.height_datum = calibration::HeightDatum::kMsl;
  } else if (heights == QStringLiteral("ellipsoid")) {
    options.height_datum = calibration::HeightDatum::kEllipsoid;
  } else {
    return FailUsage(
        "report",
        QStringLiteral("--heights wants ground, msl or ellipsoid, not '%1'").arg(heights));
  }
  options.default_database =
      parser.isSet(QStringLiteral("db"))
          ? std::filesystem::path(parser.value(QStringLiteral("db")).toStdString())
          : calibration::ProbeStore::DefaultPath();
  auto analysis =
      calibration::AnalyseFlight(parser.value(QStringLiteral("config")).toStdString(), options,
                                 StderrProgress(parser.isSet(QStringLiteral("progress"))));
  if (!analysis) return Fail("report", analysis.error());
  auto report = ui::BuildFlightReport(*analysis);
  if (const int written = WriteReport(parser, *report); written != kExitOk) return written;
  std::printf("%s: %d pages (flight %s)\n", qPrintable(parser.value(QStringLiteral("output"))),
              report->pageCount(), analysis->config.flight_id.c_str());
  return kExitOk;
}

}  // namespace

int RunReport(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QuietHeadlessQtNotices();
  QApplication app(argc, argv);
  QApplication::setApplicationName(QStringLiteral("probecal"));
  QApplication::setApplicationVersion(QStringLiteral(PROBECAL_VERSION));
  const QStringList args = QApplication::arguments().mid(2);  // after "report"
  const QString kind = args.value(0);
  if (kind == QStringLiteral("calibration")) return ReportCalibration(args);
  if (kind == QStringLiteral("flight")) return ReportFlight(args);
  if (kind.isEmpty() || kind == QStringLiteral("--help") || kind == QStringLiteral("-h")) {
    std::fputs(kReportUsage, kind.isEmpty() ? stderr : stdout);
    return kind.isEmpty() ? kExitBadInput : kExitOk;
  }
  std::fprintf(stderr, "probecal report: unknown report '%s'\n%s", qPrintable(kind), kReportUsage);
  return kExitBadInput;
}

}  // namespace probecal::app
