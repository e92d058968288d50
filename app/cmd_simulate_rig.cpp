// probecal simulate-rig: the simulated rig as a separate process on real time, for trying the
// software (GUI, `probecal rig`, sweeps) without hardware. The controller listens on a
// pseudo-terminal and the scanner on a pty or loopback TCP; the ports are printed and, with
// --write-config, a rig configuration pointing at them is written for the other programs.
// The probe is the potential-flow hemisphere or a real probe replayed from an Aeroprobe PCF file.
// Faults are injected on command through a console on stdin (fault KIND [MOTOR], clear, quit).
#include <QCommandLineParser>

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <sstream>

#include "cli_support.hpp"
#include "commands.hpp"
#include "probecal/calibration/replay_probe.hpp"
#include "probecal/core/file_io.hpp"
#include "probecal/traverse/rig_config.hpp"
#include "probecal/traverse/simulated_rig.hpp"

namespace probecal::app {
namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void OnSignal(int /*signal*/) { g_interrupted = true; }

// One line of the fault console on stdin: "fault KIND [MOTOR]" (KIND: no-reply, garbage,
// disconnect, limit, stall, estop), "clear", "quit". Returns false on "quit".
bool HandleConsoleLine(traverse::SimulatedRig& sim, const std::string& line) {
  static constexpr std::pair<const char*, traverse::RigFault> kFaults[] = {
      {"no-reply", traverse::RigFault::kNoReply},      {"garbage", traverse::RigFault::kGarbage},
      {"disconnect", traverse::RigFault::kDisconnect}, {"limit", traverse::RigFault::kLimitTrip},
      {"stall", traverse::RigFault::kStall},           {"estop", traverse::RigFault::kEStop}};
  std::istringstream in(line);
  std::string word, kind;
  int motor = 1;
  in >> word;
  if (word.empty()) return true;
  if (word == "quit") return false;
  if (word == "clear") {
    sim.ClearFaults();
    std::printf("ok clear\n");
  } else if (word == "fault" && (in >> kind)) {
    if (!(in >> motor)) motor = 1;
    const auto* f = std::find_if(std::begin(kFaults), std::end(kFaults),
                                 [&](const auto& e) { return kind == e.first; });
    if (f == std::end(kFaults) || motor < 1 || motor > 4) {
      std::printf("error: unknown fault '%s' (no-reply garbage disconnect limit stall estop)\n",
                  kind.c_str());
    } else {
      sim.InjectFault(f->second, motor);
      std::printf("ok fault %s motor %d\n", f->first, motor);
    }
  } else {
    std::printf("error: commands are: fault KIND [MOTOR] | clear | quit\n");
  }
  std::fflush(stdout);
  return true;
}

}  // namespace

int RunSimulateRig(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral(
      "Run the simulated rig (controller + scanner + probe in a tunnel) on real time until "
      "interrupted or --duration has passed; prints the ports."));
  parser.addOption({QStringLiteral("controller"), QStringLiteral("vxm (default) or grbl."),
                    QStringLiteral("KIND"), QStringLiteral("vxm")});
  parser.addOption({QStringLiteral("scanner"), QStringLiteral("dsa3217 (default) or streamer."),
                    QStringLiteral("KIND"), QStringLiteral("dsa3217")});
  parser.addOption({QStringLiteral("config"),
                    QStringLiteral("Simulate this rig configuration (ports are replaced)."),
                    QStringLiteral("RIG.json")});
  parser.addOption({QStringLiteral("probe"),
                    QStringLiteral("hemisphere (default) or an Aeroprobe PCF file to replay."),
                    QStringLiteral("PROBE"), QStringLiteral("hemisphere")});
  parser.addOption({QStringLiteral("q"), QStringLiteral("Tunnel dynamic pressure, Pa (600)."),
                    QStringLiteral("PA"), QStringLiteral("600")});
  parser.addOption({QStringLiteral("write-config"),
                    QStringLiteral("Write the rig configuration with the simulators' ports here."),
                    QStringLiteral("FILE")});
  parser.addOption({QStringLiteral("duration"),
                    QStringLiteral("Stop after this many seconds (default: until interrupted)."),
                    QStringLiteral("S")});
  int exit_code = kExitOk;
  if (!ParseOrExplain(parser, arguments, exit_code)) return exit_code;

  traverse::SimulatedRigOptions options;
  if (parser.isSet(QStringLiteral("config"))) {
    auto rig = traverse::ReadRigConfig(parser.value(QStringLiteral("config")).toStdString());
    if (!rig) return Fail("simulate-rig", rig.error());
    options.rig = *rig;
  } else {
    const QString c = parser.value(QStringLiteral("controller"));
    const QString s = parser.value(QStringLiteral("scanner"));
    if (c != QStringLiteral("vxm") && c != QStringLiteral("grbl")) {
      return FailUsage("simulate-rig", QStringLiteral("--controller must be vxm or grbl"));
    }
    if (s != QStringLiteral("dsa3217") && s != QStringLiteral("streamer")) {
      return FailUsage("simulate-rig", QStringLiteral("--scanner must be dsa3217 or streamer"));
    }
    options.rig = traverse::DefaultSimulatedRigConfig(
        c == QStringLiteral("grbl") ? traverse::ControllerKind::kGrbl
                                    : traverse::ControllerKind::kVxm,
        s == QStringLiteral("streamer") ? traverse::ScannerKind::kSerialStreamer
                                        : traverse::ScannerKind::kDsa3217);
  }
  auto q = ParseNumberList(parser.value(QStringLiteral("q")), "--q");
  if (!q || q->size() != 1 || !((*q)[0] > 0.0)) {
    return FailUsage("simulate-rig", QStringLiteral("--q must be one positive number (Pa)"));
  }
  options.tunnel.dynamic_pressure_pa = (*q)[0];
  double duration_s = -1.0;
  if (parser.isSet(QStringLiteral("duration"))) {
    auto d = ParseNumberList(parser.value(QStringLiteral("duration")), "--duration");
    if (!d || d->size() != 1 || !((*d)[0] >= 0.0)) {
      return FailUsage("simulate-rig", QStringLiteral("--duration must be seconds >= 0"));
    }
    duration_s = (*d)[0];
  }
  const QString probe = parser.value(QStringLiteral("probe"));
  if (probe != QStringLiteral("hemisphere")) {
    auto replay = calibration::ReplayProbeFromPcf(probe.toStdString());
    if (!replay) return Fail("simulate-rig", replay.error());
    options.probe = *replay;
  }

  if (int rc = RefuseOutput("simulate-rig", PathValue(parser, QStringLiteral("write-config")), {});
      rc != 0) {
    return rc;
  }
  auto clock = std::make_shared<SteadyClock>();
  auto sim = traverse::SimulatedRig::Start(options, clock);
  if (!sim) return Fail("simulate-rig", sim.error(), kExitFailure);
  const traverse::RigConfig& config = (*sim)->config();
  if (parser.isSet(QStringLiteral("write-config"))) {
    const std::string path = PathValue(parser, QStringLiteral("write-config"));
    if (auto ok = WriteFileAtomically(path, traverse::WriteRigConfig(config)); !ok) {
      return Fail("simulate-rig", ok.error(), kExitFailure);
    }
  }
  // Before "ready": a supervisor may send SIGTERM as soon as it reads that line.
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  std::printf("SIMULATED rig '%s' (probe: %s)\n", config.name.c_str(),
              options.probe ? options.probe->name().c_str() : "potential-flow hemisphere");
  std::printf("controller %s: %s\n", std::string(ToString(config.traverse.controller)).c_str(),
              config.traverse.port.c_str());
  std::printf("scanner    %s: %s\n", std::string(ToString(config.scanner.driver)).c_str(),
              config.scanner.port.c_str());
  std::printf(
      "fault console on stdin: fault no-reply|garbage|disconnect|limit|stall|estop "
      "[MOTOR] | clear | quit\n");
  std::printf("ready\n");
  std::fflush(stdout);

  const auto start = std::chrono::steady_clock::now();
  bool console = true;  // stdin: the fault console, until it closes
  std::string pending;
  while (!g_interrupted) {
    if (duration_s >= 0.0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >=
            duration_s) {
      break;
    }
    pollfd in{STDIN_FILENO, POLLIN, 0};
    if (::poll(&in, console ? 1 : 0, 50) <= 0 || (in.revents & (POLLIN | POLLHUP)) == 0) continue;
    char buffer[256];
    const ssize_t n = ::read(STDIN_FILENO, buffer, sizeof buffer);
    if (n <= 0) {
      console = false;  // closed or /dev/null: keep serving until the duration or a signal
      continue;
    }
    pending.append(buffer, static_cast<std::size_t>(n));
    for (std::size_t eol; (eol = pending.find('\n')) != std::string::npos;) {
      const std::string line = pending.substr(0, eol);
      pending.erase(0, eol + 1);
      if (!HandleConsoleLine(**sim, line)) g_interrupted = true;
    }
  }
  (*sim)->Stop();
  return kExitOk;
}

}  // namespace probecal::app
