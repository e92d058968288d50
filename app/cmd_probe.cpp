// The probe library from the command line: `probe add|list|show`, `calibrations --probe NAME`,
// and `import pcf FILE... --probe NAME` (Aeroprobe PCF files stored as sweeps of the probe).
#include <QCommandLineParser>

#include <cstdio>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "commands.hpp"
#include "probecal/calibration/pcf_import.hpp"
#include "probecal/calibration/pcf_reader.hpp"
#include "store_support.hpp"

namespace probecal::app {
namespace {

nlohmann::json ProbeJson(const calibration::ProbeRecord& p) {
  return {{"id", p.id},
          {"name", p.name},
          {"serial", p.serial},
          {"holes", p.holes},
          {"geometry", p.geometry},
          {"notes", p.notes},
          {"created", p.created_utc}};
}

nlohmann::json CalibrationJson(const calibration::CalibrationRecord& c) {
  nlohmann::json validation = nlohmann::json::object();
  try {
    validation = nlohmann::json::parse(c.validation_json);
  } catch (const nlohmann::json::exception&) {
  }
  return {{"version", c.version},    {"method", c.method},     {"definition", c.definition},
          {"sweeps", c.sweep_ids},   {"software", c.software}, {"created", c.created_utc},
          {"validation", validation}};
}

// "alpha 0.031 beta 0.027 deg, q 0.21 %" from a stored validation report, when it has one.
std::string ValidationLine(const nlohmann::json& v) {
  auto rmse = [&](const char* k) {
    return v.contains(k) && v[k].contains("rmse") && v[k]["rmse"].is_number()
               ? v[k]["rmse"].get<double>()
               : std::nan("");
  };
  return "RMSE alpha " + Fixed(rmse("alpha_deg"), 3) + " beta " + Fixed(rmse("beta_deg"), 3) +
         " deg, q " + Fixed(100.0 * rmse("q_rel"), 2) + " %";
}

int ProbeAdd(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral("Add a probe to the library."));
  parser.addPositionalArgument(QStringLiteral("name"), QStringLiteral("Probe name, e.g. Kirk."));
  parser.addOption(
      {QStringLiteral("serial"), QStringLiteral("Serial number."), QStringLiteral("S")});
  parser.addOption({QStringLiteral("holes"), QStringLiteral("Number of holes (5)."),
                    QStringLiteral("N"), QStringLiteral("5")});
  parser.addOption(
      {QStringLiteral("geometry"), QStringLiteral("Tip shape and size."), QStringLiteral("TEXT")});
  parser.addOption({QStringLiteral("notes"), QStringLiteral("Notes."), QStringLiteral("TEXT")});
  AddDbOption(parser);
  parser.addHelpOption();
  QStringList argv = arguments.mid(1);
  argv[0] = QStringLiteral("probecal probe add");
  if (!parser.parse(argv)) return FailUsage("probe add", parser.errorText());
  if (parser.isSet(QStringLiteral("help"))) {
    std::fputs(qPrintable(parser.helpText()), stdout);
    return kExitOk;
  }
  if (parser.positionalArguments().size() != 1) {
    return FailUsage("probe add", QStringLiteral("give exactly one probe name"));
  }
  calibration::ProbeRecord p;
  p.name = parser.positionalArguments()[0].toStdString();
  p.serial = parser.value(QStringLiteral("serial")).toStdString();
  bool ok = false;
  p.holes = parser.value(QStringLiteral("holes")).toInt(&ok);
  if (!ok || p.holes != 5) {
    return FailUsage("probe add", QStringLiteral("--holes: only five-hole probes are supported"));
  }
  p.geometry = parser.value(QStringLiteral("geometry")).toStdString();
  p.notes = parser.value(QStringLiteral("notes")).toStdString();
  auto store = OpenStore(parser, calibration::ProbeStore::Access::kCreate);
  if (!store) return Fail("probe add", store.error());
  auto added = store->AddProbe(p);
  if (!added) return Fail("probe add", added.error());
  std::printf("probe %s added (id %lld) to %s\n", added->name.c_str(),
              static_cast<long long>(added->id), store->path().string().c_str());
  return kExitOk;
}

int ProbeListOrShow(const QStringList& arguments, bool show) {
  QCommandLineParser parser;
  parser.addPositionalArgument(QStringLiteral("name"), QStringLiteral("Probe name (show)."));
  parser.addOption({QStringLiteral("json"), QStringLiteral("Print JSON.")});
  AddDbOption(parser);
  parser.addHelpOption();
  QStringList argv = arguments.mid(1);
  argv[0] = show ? QStringLiteral("probecal probe show") : QStringLiteral("probecal probe list");
  if (!parser.parse(argv)) return FailUsage("probe", parser.errorText());
  if (parser.isSet(QStringLiteral("help"))) {
    std::fputs(qPrintable(parser.helpText()), stdout);
    return kExitOk;
  }
  auto store = OpenStore(parser);
  if (!store) return Fail("probe", store.error());
  const bool json = parser.isSet(QStringLiteral("json"));
  if (!show) {
    auto probes = store->ListProbes();
    if (!probes) return Fail("probe list", probes.error(), kExitFailure);
    nlohmann::json out = nlohmann::json::array();
    for (const auto& p : *probes) {
      auto cals = store->ListCalibrations(p.id);
      const std::size_t n = cals ? cals->size() : 0;
      if (json) {
        out.push_back(ProbeJson(p));
        out.back()["calibrations"] = n;
      } else {
        std::printf("%-12s serial %-12s %zu calibration version(s)\n", p.name.c_str(),
                    p.serial.empty() ? "-" : p.serial.c_str(), n);
      }
    }
    if (json) std::printf("%s\n", out.dump(2).c_str());
    return kExitOk;
  }
  if (parser.positionalArguments().size() != 1) {
    return FailUsage("probe show", QStringLiteral("give one probe name"));
  }
  auto probe = store->FindProbe(parser.positionalArguments()[0].toStdString());
  if (!probe) return Fail("probe show", probe.error());
  auto sweeps = store->ListSweeps(probe->id);
  auto cals = store->ListCalibrations(probe->id);
  auto fr = store->LatestFrequencyResponse(probe->id);
  if (!sweeps) return Fail("probe show", sweeps.error(), kExitFailure);
  if (!cals) return Fail("probe show", cals.error(), kExitFailure);
  if (!fr) return Fail("probe show", fr.error(), kExitFailure);
  nlohmann::json out = ProbeJson(*probe);
  out["sweeps"] = nlohmann::json::array();
  for (const auto& s : *sweeps) {
    out["sweeps"].push_back({{"id", s.id},
                             {"source", s.source},
                             {"status", std::string(calibration::ToString(s.status))},
                             {"planned_points", s.planned_points},
                             {"created", s.created_utc}});
  }
  out["calibrations"] = nlohmann::json::array();
  for (const auto& c : *cals) out["calibrations"].push_back(CalibrationJson(c));
  if (*fr) {
    out["frequency_response"] = {{"natural_frequency_hz", (*fr)->natural_frequency_hz},
                                 {"damping_ratio", (*fr)->damping_ratio},
                                 {"delay_s", (*fr)->delay_s},
                                 {"source", (*fr)->source}};
  }
  if (json) {
    std::printf("%s\n", out.dump(2).c_str());
    return kExitOk;
  }
  std::printf("probe %s (serial %s, %d holes)\n", probe->name.c_str(),
              probe->serial.empty() ? "-" : probe->serial.c_str(), probe->holes);
  if (!probe->notes.empty()) std::printf("  %s\n", probe->notes.c_str());
  std::printf("sweeps:\n");
  for (const auto& s : out["sweeps"]) {
    std::printf("  %4lld  %-10s %5d points  %s\n", s["id"].get<long long>(),
                s["status"].get<std::string>().c_str(), s["planned_points"].get<int>(),
                s["source"].get<std::string>().c_str());
  }
  std::printf("calibrations:\n");
  for (const auto& c : *cals) {
    std::printf("  v%-3d %-6s %-15s %s  %s\n", c.version, c.method.c_str(), c.definition.c_str(),
                c.created_utc.c_str(), ValidationLine(CalibrationJson(c)["validation"]).c_str());
  }
  if (*fr) {
    std::printf("frequency response: fn %.1f Hz, damping %.3f, delay %.2f ms (%s)\n",
                (*fr)->natural_frequency_hz, (*fr)->damping_ratio, 1e3 * (*fr)->delay_s,
                (*fr)->source.c_str());
  }
  return kExitOk;
}

}  // namespace

int RunProbe(const QStringList& arguments) {
  const QString sub = arguments.value(1);
  if (sub == QStringLiteral("add")) return ProbeAdd(arguments);
  if (sub == QStringLiteral("list")) return ProbeListOrShow(arguments, false);
  if (sub == QStringLiteral("show")) return ProbeListOrShow(arguments, true);
  if (sub == QStringLiteral("--help") || sub == QStringLiteral("-h")) {
    std::fputs(
        "usage: probecal probe add NAME [--serial S] [--db PATH]\n"
        "       probecal probe list [--json] [--db PATH]\n"
        "       probecal probe show NAME [--json] [--db PATH]\n"
        "(probecal probe add --help for the options of each)\n",
        stdout);
    return kExitOk;
  }
  return FailUsage("probe", QStringLiteral("usage: probecal probe add|list|show ... [--db PATH]"));
}

int RunCalibrations(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral("List the calibration versions of a probe."));
  parser.addOption(
      {QStringLiteral("probe"), QStringLiteral("Probe name."), QStringLiteral("NAME")});
  parser.addOption({QStringLiteral("json"), QStringLiteral("Print JSON.")});
  AddDbOption(parser);
  int code = 0;
  if (!ParseOrExplain(parser, arguments, code)) return code;
  if (!parser.isSet(QStringLiteral("probe"))) {
    return FailUsage("calibrations", QStringLiteral("--probe NAME is required"));
  }
  auto store = OpenStore(parser);
  if (!store) return Fail("calibrations", store.error());
  auto probe = store->FindProbe(parser.value(QStringLiteral("probe")).toStdString());
  if (!probe) return Fail("calibrations", probe.error());
  auto cals = store->ListCalibrations(probe->id);
  if (!cals) return Fail("calibrations", cals.error(), kExitFailure);
  nlohmann::json out = nlohmann::json::array();
  for (const auto& c : *cals) {
    out.push_back(CalibrationJson(c));
    if (!parser.isSet(QStringLiteral("json"))) {
      std::printf("%s v%d  %s %s  from sweeps", probe->name.c_str(), c.version, c.method.c_str(),
                  c.definition.c_str());
      for (auto id : c.sweep_ids) std::printf(" %lld", static_cast<long long>(id));
      std::printf("  %s\n", ValidationLine(out.back()["validation"]).c_str());
    }
  }
  if (parser.isSet(QStringLiteral("json"))) std::printf("%s\n", out.dump(2).c_str());
  return kExitOk;
}

int RunImport(const QStringList& arguments) {
  if (arguments.value(1) == QStringLiteral("calibration")) return ImportCalibration(arguments);
  if (arguments.value(1) == QStringLiteral("--help") ||
      arguments.value(1) == QStringLiteral("-h")) {
    std::fputs(
        "usage: probecal import pcf FILE... --probe NAME [--db PATH]\n"
        "       probecal import calibration FILE --probe NAME [--db PATH]\n"
        "(probecal import pcf --help for the options of each)\n",
        stdout);
    return kExitOk;
  }
  if (arguments.value(1) != QStringLiteral("pcf")) {
    return FailUsage("import", QStringLiteral("usage: probecal import pcf FILE... --probe NAME | "
                                              "import calibration FILE --probe NAME"));
  }
  QCommandLineParser parser;
  parser.setApplicationDescription(
      QStringLiteral("Store Aeroprobe PCF files as sweeps of a probe (created if missing)."));
  parser.addPositionalArgument(QStringLiteral("files"), QStringLiteral("PCF files."));
  parser.addOption(
      {QStringLiteral("probe"), QStringLiteral("Probe name."), QStringLiteral("NAME")});
  AddDbOption(parser);
  parser.addHelpOption();
  QStringList argv = arguments.mid(1);
  argv[0] = QStringLiteral("probecal import pcf");
  if (!parser.parse(argv)) return FailUsage("import", parser.errorText());
  if (parser.isSet(QStringLiteral("help"))) {
    std::fputs(qPrintable(parser.helpText()), stdout);
    return kExitOk;
  }
  const QStringList files = parser.positionalArguments();
  if (files.isEmpty() || !parser.isSet(QStringLiteral("probe"))) {
    return FailUsage("import", QStringLiteral("give PCF files and --probe NAME"));
  }
  // Read everything first: a bad file imports nothing.
  std::vector<calibration::PcfFile> pcfs;
  for (const QString& f : files) {
    auto pcf = calibration::ReadPcfFile(f.toStdString());
    if (!pcf) return Fail("import", pcf.error());
    pcfs.push_back(std::move(*pcf));
  }
  auto store = OpenStore(parser, calibration::ProbeStore::Access::kCreate);
  if (!store) return Fail("import", store.error());
  const std::string name = parser.value(QStringLiteral("probe")).toStdString();
  auto probe = store->FindProbe(name);
  if (!probe) {
    calibration::ProbeRecord p;
    p.name = name;
    p.serial = pcfs.front().serial;
    p.notes = "created by import of " + files.front().toStdString();
    probe = store->AddProbe(p);
    if (!probe) return Fail("import", probe.error(), kExitFailure);
    std::printf("probe %s created (serial %s)\n", name.c_str(), p.serial.c_str());
  }
  for (std::size_t i = 0; i < pcfs.size(); ++i) {
    auto sweep = calibration::ImportPcfAsSweep(
        *store, probe->id, pcfs[i], DescribeSource(files[static_cast<int>(i)].toStdString()));
    if (!sweep) return Fail("import", sweep.error());
    std::printf("sweep %lld: %s, %d points (Mach %.3f)\n", static_cast<long long>(sweep->id),
                files[static_cast<int>(i)].toStdString().c_str(), sweep->planned_points,
                pcfs[i].mach_nominal);
  }
  return kExitOk;
}

}  // namespace probecal::app
