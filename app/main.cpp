// probecal: five-hole-probe calibration workstation. With no command (or `gui`) it opens the main
// window (QApplication); every other function is a subcommand on QCoreApplication, headless.
#include <QCoreApplication>
#include <QStringList>

#include <cstdio>
#include <string_view>

#include "cli_support.hpp"
#include "commands.hpp"
#include "probecal/core/temporary_files.hpp"

namespace {

constexpr const char* kUsage =
    "usage: probecal [<command>] [options]   (probecal <command> --help for its options)\n"
    "\n"
    "With no command: the workstation window (probecal gui [--db LIBRARY.db]).\n"
    "\n"
    "commands:\n"
    "  gui         the workstation window (Rig, Sweep, Fit panels)\n"
    "  fit         fit a probe calibration from Aeroprobe PCF files and validate it\n"
    "  apply       apply a calibration file to a table of hole pressures\n"
    "  survey      fit and validate every PCF file below a folder; fleet statistics\n"
    "  pcf-export  write the points of a PCF file as an apply input table\n"
    "  rig         bench checks of a rig: status, home, move, sample (--simulated: no hardware)\n"
    "  simulate-rig  run the simulated rig on pseudo-terminals/TCP for other programs\n"
    "  sweep       run (or --resume) a calibration sweep; points go to the probe library\n"
    "  probe       add|list|show probes of the library (Kirk, Spock, ...)\n"
    "  calibrations  list the calibration versions of a probe\n"
    "  import      import pcf FILE... | calibration FILE, --probe NAME: into the library\n"
    "  export      export a library calibration: --probe NAME --format json|csv|mat -o FILE\n"
    "  compare     compare two calibration versions: --probe NAME A B\n"
    "  step-response  natural frequency, damping, delay of a pressure chain from a step test\n"
    "  log         info FILE | export FILE --messages ATT,GPS -o OUT.csv (DataFlash, ULog)\n"
    "  flight      process --config FLIGHT.json -o OUT.nc: aligned streams -> wind (NetCDF, CSV)\n"
    "  simulate-flight  a synthetic flight with known wind, in the real file formats\n"
    "  report      calibration --probe NAME | flight --config FLIGHT.json, -o REPORT.pdf:\n"
    "              PDF reports, rendered headless\n"
    "  version     print the version\n";

}  // namespace

int main(int argc, char** argv) {
  probecal::app::KeepRawArguments(argc, argv);
  // No command opens the window, also when the first argument is one of its options
  // (`probecal --db LIB.db`).
  const std::string_view first = argc > 1 ? std::string_view(argv[1]) : std::string_view();
  const bool window_option = first.starts_with("--db") || first.starts_with("--rig");
  if (argc == 1 || first == "gui" || window_option) return probecal::app::RunGui(argc, argv);
  if (std::string_view(argv[1]) == "report") return probecal::app::RunReport(argc, argv);
  // A headless command killed by SIGTERM/SIGINT/SIGHUP leaves no temporary behind.
  probecal::RemoveTemporariesOnSignals();
  QCoreApplication app(argc, argv);
  QCoreApplication::setApplicationName(QStringLiteral("probecal"));
  QCoreApplication::setApplicationVersion(QStringLiteral(PROBECAL_VERSION));
  const QStringList args = QCoreApplication::arguments().mid(1);
  const QString command = args.value(0);
  using namespace probecal::app;
  if (command == QStringLiteral("--help") || command == QStringLiteral("-h") ||
      command == QStringLiteral("help")) {
    std::fputs(kUsage, stdout);
    return kExitOk;
  }
  if (command == QStringLiteral("version") || command == QStringLiteral("--version")) {
    std::printf("probecal %s\n", PROBECAL_VERSION);
    return kExitOk;
  }
  if (command == QStringLiteral("fit")) return RunFit(args);
  if (command == QStringLiteral("apply")) return RunApply(args);
  if (command == QStringLiteral("survey")) return RunSurvey(args);
  if (command == QStringLiteral("pcf-export")) return RunPcfExport(args);
  if (command == QStringLiteral("rig")) return RunRig(args);
  if (command == QStringLiteral("simulate-rig")) return RunSimulateRig(args);
  if (command == QStringLiteral("sweep")) return RunSweep(args);
  if (command == QStringLiteral("probe")) return RunProbe(args);
  if (command == QStringLiteral("calibrations")) return RunCalibrations(args);
  if (command == QStringLiteral("import")) return RunImport(args);
  if (command == QStringLiteral("export")) return RunExportCalibration(args);
  if (command == QStringLiteral("compare")) return RunCompare(args);
  if (command == QStringLiteral("step-response")) return RunStepResponse(args);
  if (command == QStringLiteral("log")) return RunLog(args);
  if (command == QStringLiteral("flight")) return RunFlight(args);
  if (command == QStringLiteral("simulate-flight")) return RunSimulateFlight(args);
  std::fprintf(stderr, "probecal: unknown command '%s'\n\n%s", qPrintable(command), kUsage);
  return kExitBadInput;
}
