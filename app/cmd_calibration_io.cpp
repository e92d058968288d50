// Calibrations in and out of the probe library: `export --probe NAME [--version N] --format
// json|csv|mat -o FILE` for the flight pipeline, `compare --probe NAME A B` (two versions, or
// --probe-b for another probe's version B), and `import calibration FILE --probe NAME` (a JSON,
// CSV or .mat calibration stored as the probe's next version).
#include <QCommandLineParser>

#include <cstdio>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "commands.hpp"
#include "probecal/calibration/calibration_compare.hpp"
#include "probecal/calibration/calibration_csv.hpp"
#include "probecal/calibration/calibration_mat.hpp"
#include "probecal/core/file_io.hpp"
#include "store_support.hpp"

namespace probecal::app {
namespace {

enum class Format { kJson, kCsv, kMat };

Result<Format> FormatOf(const QString& format, const QString& path) {
  QString f = format;
  if (f.isEmpty()) f = path.section(QLatin1Char('.'), -1).toLower();
  if (f == QStringLiteral("json")) return Format::kJson;
  if (f == QStringLiteral("csv")) return Format::kCsv;
  if (f == QStringLiteral("mat")) return Format::kMat;
  return MakeError(ErrorCode::kInvalidArgument,
                   "--format must be json, csv or mat (or FILE must end in one of them)");
}

Result<int> Version(const QString& text, const char* what) {
  bool ok = false;
  const int v = text.toInt(&ok);
  if (!ok || v < 1) {
    return MakeError(ErrorCode::kInvalidArgument,
                     std::string(what) + ": '" + text.toStdString() + "' is not a version number");
  }
  return v;
}

Result<calibration::CalibrationDocument> Stored(calibration::ProbeStore& store,
                                                const std::string& probe_name,
                                                std::optional<int> version) {
  auto probe = store.FindProbe(probe_name);
  if (!probe) return std::unexpected(probe.error());
  auto record = store.GetCalibration(probe->id, version);
  if (!record) return std::unexpected(record.error());
  return calibration::ParseCalibrationJson(
      record->document_json,
      store.path().string() + "#" + probe_name + "/v" + std::to_string(record->version));
}

void PrintStats(const char* name, const calibration::DifferenceStats& s, double scale,
                const calibration::CompareReport& r) {
  const auto& at = r.points.empty() ? calibration::ComparePoint{} : r.points[s.max_index];
  std::printf("  %-12s %10s %10s %10s   max at alpha %6.2f beta %6.2f deg\n", name,
              Fixed(s.rmse * scale, 4).c_str(), Fixed(s.max_abs * scale, 4).c_str(),
              Fixed(s.bias * scale, 4).c_str(), at.alpha_deg, at.beta_deg);
}

}  // namespace

int RunExportCalibration(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      QStringLiteral("Export a library calibration for the flight pipeline (JSON, CSV, .mat)."));
  parser.addOption(
      {QStringLiteral("probe"), QStringLiteral("Probe name."), QStringLiteral("NAME")});
  parser.addOption({QStringLiteral("version"), QStringLiteral("Version (default: latest)."),
                    QStringLiteral("N")});
  parser.addOption(
      {QStringLiteral("format"), QStringLiteral("json, csv or mat."), QStringLiteral("FORMAT")});
  parser.addOption({{QStringLiteral("o"), QStringLiteral("output")},
                    QStringLiteral("Output file."),
                    QStringLiteral("FILE")});
  AddDbOption(parser);
  int code = 0;
  if (!ParseOrExplain(parser, arguments, code)) return code;
  if (!parser.isSet(QStringLiteral("probe")) || !parser.isSet(QStringLiteral("output"))) {
    return FailUsage("export", QStringLiteral("--probe NAME and -o FILE are required"));
  }
  const QString out = parser.value(QStringLiteral("output"));
  auto format = FormatOf(parser.value(QStringLiteral("format")), out);
  if (!format) return Fail("export", format.error());
  const std::string path = PathBytes(out);
  const std::string db_path = parser.isSet(QStringLiteral("db"))
                                  ? PathValue(parser, QStringLiteral("db"))
                                  : calibration::ProbeStore::DefaultPath().string();
  if (int rc = RefuseOutput("export", path, {db_path}); rc != 0) return rc;
  std::optional<int> version;
  if (parser.isSet(QStringLiteral("version"))) {
    auto v = Version(parser.value(QStringLiteral("version")), "--version");
    if (!v) return Fail("export", v.error());
    version = *v;
  }
  auto store = OpenStore(parser);
  if (!store) return Fail("export", store.error());
  auto doc = Stored(*store, parser.value(QStringLiteral("probe")).toStdString(), version);
  if (!doc) return Fail("export", doc.error());
  Status ok;
  switch (*format) {
    case Format::kJson:
      ok = WriteFileAtomically(path, calibration::WriteCalibrationJson(*doc));
      break;
    case Format::kCsv:
      ok = calibration::WriteCalibrationCsvFile(*doc, path);
      break;
    case Format::kMat:
      ok = calibration::WriteCalibrationMat(*doc, path);
      break;
  }
  if (!ok) return Fail("export", ok.error(), kExitFailure);
  std::printf("exported %s to %s\n", parser.value(QStringLiteral("probe")).toStdString().c_str(),
              path.c_str());
  return kExitOk;
}

int RunCompare(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral(
      "Difference of two calibration versions at equal measured coefficients (B - A)."));
  parser.addPositionalArgument(QStringLiteral("A"), QStringLiteral("Version A."));
  parser.addPositionalArgument(QStringLiteral("B"), QStringLiteral("Version B."));
  parser.addOption(
      {QStringLiteral("probe"), QStringLiteral("Probe name."), QStringLiteral("NAME")});
  parser.addOption({QStringLiteral("probe-b"),
                    QStringLiteral("Version B is of this probe (default: the same)."),
                    QStringLiteral("NAME")});
  parser.addOption({QStringLiteral("csv"), QStringLiteral("Write the compared points here."),
                    QStringLiteral("FILE")});
  parser.addOption({QStringLiteral("json"), QStringLiteral("Print JSON.")});
  AddDbOption(parser);
  parser.addHelpOption();
  QStringList argv = arguments;
  argv[0] = QStringLiteral("probecal compare");
  if (!parser.parse(argv)) return FailUsage("compare", parser.errorText());
  if (parser.isSet(QStringLiteral("help"))) {
    std::fputs(qPrintable(parser.helpText()), stdout);
    return kExitOk;
  }
  const QStringList v = parser.positionalArguments();
  if (!parser.isSet(QStringLiteral("probe")) || v.size() != 2) {
    return FailUsage("compare", QStringLiteral("usage: probecal compare --probe NAME A B"));
  }
  auto va = Version(v[0], "A");
  auto vb = Version(v[1], "B");
  if (!va) return Fail("compare", va.error());
  if (!vb) return Fail("compare", vb.error());
  auto store = OpenStore(parser);
  if (!store) return Fail("compare", store.error());
  const std::string name_a = parser.value(QStringLiteral("probe")).toStdString();
  const std::string name_b = parser.isSet(QStringLiteral("probe-b"))
                                 ? parser.value(QStringLiteral("probe-b")).toStdString()
                                 : name_a;
  auto a = Stored(*store, name_a, *va);
  if (!a) return Fail("compare", a.error());
  auto b = Stored(*store, name_b, *vb);
  if (!b) return Fail("compare", b.error());
  auto report = calibration::CompareCalibrations(a->calibration, b->calibration);
  if (!report) return Fail("compare", report.error());
  const std::string csv_path = PathValue(parser, QStringLiteral("csv"));
  if (int rc = RefuseOutput("compare", csv_path, {}); rc != 0) return rc;
  if (parser.isSet(QStringLiteral("csv"))) {
    if (auto ok = WriteFileAtomically(csv_path, calibration::ComparePointsCsv(*report)); !ok) {
      return Fail("compare", ok.error(), kExitFailure);
    }
  }
  auto stats = [](const calibration::DifferenceStats& s) {
    return nlohmann::json{{"rmse", s.rmse}, {"max_abs", s.max_abs}, {"bias", s.bias}};
  };
  if (parser.isSet(QStringLiteral("json"))) {
    std::printf("%s\n", nlohmann::json{{"a", {{"probe", name_a}, {"version", *va}}},
                                       {"b", {{"probe", name_b}, {"version", *vb}}},
                                       {"points", report->points.size()},
                                       {"max_cone_deg", report->max_cone_deg},
                                       {"alpha_deg", stats(report->alpha_deg)},
                                       {"beta_deg", stats(report->beta_deg)},
                                       {"cp_total", stats(report->cp_total)},
                                       {"cp_static", stats(report->cp_static)},
                                       {"q_rel", stats(report->q_rel)}}
                            .dump(2)
                            .c_str());
    return kExitOk;
  }
  std::printf("%s v%d -> %s v%d over %zu points (cone <= %.1f deg), B - A:\n", name_a.c_str(), *va,
              name_b.c_str(), *vb, report->points.size(), report->max_cone_deg);
  std::printf("  %-12s %10s %10s %10s\n", "", "RMSE", "max", "bias");
  PrintStats("alpha[deg]", report->alpha_deg, 1.0, *report);
  PrintStats("beta[deg]", report->beta_deg, 1.0, *report);
  PrintStats("q[%]", report->q_rel, 100.0, *report);
  return kExitOk;
}

int ImportCalibration(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.setApplicationDescription(
      QStringLiteral("Store a calibration file (JSON, CSV or .mat) as the probe's next version."));
  parser.addPositionalArgument(QStringLiteral("file"), QStringLiteral("Calibration file."));
  parser.addOption(
      {QStringLiteral("probe"), QStringLiteral("Probe name."), QStringLiteral("NAME")});
  AddDbOption(parser);
  parser.addHelpOption();
  QStringList argv = arguments.mid(1);
  argv[0] = QStringLiteral("probecal import calibration");
  if (!parser.parse(argv)) return FailUsage("import", parser.errorText());
  if (parser.isSet(QStringLiteral("help"))) {
    std::fputs(qPrintable(parser.helpText()), stdout);
    return kExitOk;
  }
  if (parser.positionalArguments().size() != 1 || !parser.isSet(QStringLiteral("probe"))) {
    return FailUsage("import",
                     QStringLiteral("usage: probecal import calibration FILE --probe NAME"));
  }
  const QString file = parser.positionalArguments()[0];
  auto format = FormatOf({}, file);
  if (!format) return Fail("import", format.error());
  const std::string path = PathBytes(file);
  Result<calibration::CalibrationDocument> doc =
      *format == Format::kJson  ? calibration::ReadCalibrationFile(path)
      : *format == Format::kCsv ? calibration::ReadCalibrationCsvFile(path)
                                : calibration::ReadCalibrationMat(path);
  if (!doc) return Fail("import", doc.error());
  auto store = OpenStore(parser);
  if (!store) return Fail("import", store.error());
  auto probe = store->FindProbe(parser.value(QStringLiteral("probe")).toStdString());
  if (!probe) return Fail("import", probe.error());
  auto stored = store->AddCalibration(probe->id, *doc, {});
  if (!stored) return Fail("import", stored.error(), kExitFailure);
  std::printf("stored %s as %s version %d\n", path.c_str(), probe->name.c_str(), stored->version);
  return kExitOk;
}

}  // namespace probecal::app
