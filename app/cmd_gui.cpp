// `probecal` with no command (or `probecal gui [--db LIBRARY.db] [--rig RIG.json]`): the desktop
// workstation.
// Needs a display (X11/Wayland) or QT_QPA_PLATFORM=offscreen; without either it says so and
// exits instead of aborting inside Qt.
#include <QApplication>
#include <QCommandLineParser>
#include <QFileInfo>

#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "cli_support.hpp"
#include "commands.hpp"
#include "gui_tour.hpp"
#include "probecal/ui/main_window.hpp"
#include "probecal/ui/rig_panel.hpp"
#include "probecal/ui/termination_signals.hpp"

namespace probecal::app {

namespace {

bool HaveDisplay() {
  for (const char* v : {"QT_QPA_PLATFORM", "DISPLAY", "WAYLAND_DISPLAY"}) {
    const char* value = std::getenv(v);
    if (value != nullptr && *value != '\0') return true;
  }
  return false;
}

}  // namespace

int RunGui(int argc, char** argv) {
  // Help needs no display (and must not open the window).
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--help" || a == "-h") {
      std::fputs(
          "usage: probecal [gui] [--db LIBRARY.db] [--rig RIG.json]\n"
          "The probecal workstation (Qt GUI): Rig, Sweep, Fit, Probe library and Flight\n"
          "panels. Needs a display (or QT_QPA_PLATFORM=offscreen). SIGTERM, SIGINT and\n"
          "SIGHUP close it like the close button (docs/workstation.md).\n",
          stdout);
      return kExitOk;
    }
  }
  if (!HaveDisplay()) {
    std::fputs(
        "probecal: no display for the workstation (DISPLAY/WAYLAND_DISPLAY unset); run a command "
        "(probecal --help) or set QT_QPA_PLATFORM=offscreen\n",
        stderr);
    return kExitBadInput;
  }
  QuietHeadlessQtNotices();
  QApplication app(argc, argv);
  QApplication::setApplicationName(QStringLiteral("probecal"));
  QApplication::setOrganizationName(QStringLiteral("probecal"));
  QApplication::setApplicationVersion(QStringLiteral(PROBECAL_VERSION));
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral("The probecal workstation (Qt GUI)."));
  parser.addOption({QStringLiteral("db"), QStringLiteral("Probe library (SQLite)."),
                    QStringLiteral("LIBRARY.db")});
  parser.addOption({QStringLiteral("rig"),
                    QStringLiteral("Rig configuration to open in the Rig panel (the real rig it "
                                   "describes, not the simulator)."),
                    QStringLiteral("RIG.json")});
  parser.addOption({QStringLiteral("tour"),
                    QStringLiteral("Drive a session on the simulated rig and save a screenshot of "
                                   "each panel into DIR, then quit."),
                    QStringLiteral("DIR")});
  parser.addOption({QStringLiteral("plan"), QStringLiteral("Sweep plan of the tour."),
                    QStringLiteral("PLAN.json")});
  parser.addOption({QStringLiteral("flight"), QStringLiteral("Flight of the tour."),
                    QStringLiteral("FLIGHT.json")});
  QStringList args = QApplication::arguments().mid(1);
  if (args.value(0) != QStringLiteral("gui")) args.prepend(QStringLiteral("gui"));
  int code = 0;
  if (!ParseOrExplain(parser, args, code)) return code;
  if (parser.isSet(QStringLiteral("tour"))) {
    return RunGuiTour(parser.value(QStringLiteral("tour")), parser.value(QStringLiteral("db")),
                      parser.value(QStringLiteral("plan")), parser.value(QStringLiteral("flight")));
  }
  // Checked before the window (and its library) exists: a bad argument creates nothing.
  const QString rig = parser.value(QStringLiteral("rig"));
  if (parser.isSet(QStringLiteral("rig")) && !QFileInfo(rig).isFile()) {
    std::fprintf(stderr, "probecal gui: --rig %s: no such file\n", qPrintable(rig));
    return kExitBadInput;
  }
  ui::MainWindow window(parser.value(QStringLiteral("db")));
  if (!rig.isEmpty()) {
    window.rigPanel()->setConfigPath(QFileInfo(rig).absoluteFilePath());  // unticks Simulated
  }
  // SIGTERM/SIGINT/SIGHUP close the window like its close button: motion stopped, devices
  // closed, settings saved, exit 0.
  ui::TerminationSignals termination(&window);
  window.show();
  return QApplication::exec();
}

}  // namespace probecal::app
