// probecal rig: bench checks of a rig from its configuration, as a sequence of actions run in one
// session: status, home, move PITCH YAW (stage degrees), flow ALPHA BETA (flow degrees), stop,
// sample SECONDS. With --simulated the rig is the in-process simulator on a virtual clock (ports
// of the configuration are replaced), so the command runs anywhere and faster than real time.
#include <QCommandLineParser>

#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "commands.hpp"
#include "probecal/core/delimited_text.hpp"
#include "probecal/core/text_format.hpp"
#include "probecal/core/units.hpp"
#include "probecal/traverse/rig.hpp"
#include "probecal/traverse/simulated_rig.hpp"

namespace probecal::app {
namespace {

// The longest `sample`: an hour of frames (360 000 at 100 Hz) is more than any bench check.
constexpr double kMaxSampleSeconds = 3600.0;

using traverse::Rig;

// Positions (and the flow angles from them) are null until the axes are homed: before the
// reference run the controller's count is relative to wherever it started (issue 23).
nlohmann::json StatusJson(const traverse::TraverseStatus& s) {
  const auto known = [](std::optional<double> v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  auto axis = [&](const traverse::AxisStatus& a) {
    return nlohmann::json{{"position_deg", known(a.known_position_deg())},
                          {"position_steps", a.position_steps},
                          {"homed", a.homed},
                          {"moving", a.moving},
                          {"limit_positive", a.limit_positive},
                          {"limit_negative", a.limit_negative}};
  };
  return {{"pitch", axis(s.pitch)},
          {"yaw", axis(s.yaw)},
          {"alpha_deg", s.positions_known() ? nlohmann::json(units::RadToDeg(s.flow.alpha_rad))
                                            : nlohmann::json(nullptr)},
          {"beta_deg", s.positions_known() ? nlohmann::json(units::RadToDeg(s.flow.beta_rad))
                                           : nlohmann::json(nullptr)},
          {"halted", s.halted}};
}

nlohmann::json SampleJson(const traverse::RigSamples& s, double rate_hz) {
  auto stats = [](const std::vector<double>& v) {
    double mean = 0.0, m2 = 0.0;
    for (double x : v) mean += x;
    mean /= static_cast<double>(v.size());
    for (double x : v) m2 += (x - mean) * (x - mean);
    return nlohmann::json{{"mean_pa", mean},
                          {"std_pa", std::sqrt(m2 / std::max<double>(1.0, v.size() - 1.0))}};
  };
  nlohmann::json holes = nlohmann::json::object();
  for (int h = 0; h < 5; ++h) holes["P" + std::to_string(h + 1)] = stats(s.hole_pa[h]);
  return {{"frames", s.size()},
          {"rate_hz", rate_hz},
          {"missing_frames", s.missing_frames},
          {"gap", (s.flags & traverse::kBlockGap) != 0},
          {"saturated", (s.flags & traverse::kBlockSaturated) != 0},
          {"holes", holes},
          {"q", stats(s.dynamic_pa)}};
}

void PrintSample(const nlohmann::json& j) {
  std::printf("sample: %zu frames at %.1f Hz%s\n", j["frames"].get<std::size_t>(),
              j["rate_hz"].get<double>(), j["gap"].get<bool>() ? " (GAP: frames missing)" : "");
  for (int h = 1; h <= 5; ++h) {
    const auto& p = j["holes"]["P" + std::to_string(h)];
    std::printf("  P%d  %10.2f Pa  (std %.2f)\n", h, p["mean_pa"].get<double>(),
                p["std_pa"].get<double>());
  }
  std::printf("  q   %10.2f Pa  (std %.2f)\n", j["q"]["mean_pa"].get<double>(),
              j["q"]["std_pa"].get<double>());
}

void PrintStatus(const nlohmann::json& j) {
  const auto degrees = [](const nlohmann::json& v) {
    return v.is_null() ? std::string("  unknown    ") : FormatText("%9.3f deg", v.get<double>());
  };
  for (const char* axis : {"pitch", "yaw"}) {
    const auto& a = j[axis];
    std::printf("%-5s %s  %8lld steps  %s%s%s%s\n", axis, degrees(a["position_deg"]).c_str(),
                static_cast<long long>(a["position_steps"].get<std::int64_t>()),
                a["homed"].get<bool>() ? "homed" : "NOT HOMED",
                a["moving"].get<bool>() ? ", moving" : "",
                a["limit_positive"].get<bool>() ? ", LIMIT+" : "",
                a["limit_negative"].get<bool>() ? ", LIMIT-" : "");
  }
  std::printf("flow  alpha %s  beta %s%s\n", degrees(j["alpha_deg"]).c_str(),
              degrees(j["beta_deg"]).c_str(),
              j["halted"].get<bool>() ? "  (HALTED after a fault)" : "");
}

Result<double> Number(const QStringList& a, int i, const char* what) {
  if (i >= a.size()) {
    return MakeError(ErrorCode::kInvalidArgument, std::string(what) + ": a number is missing");
  }
  const auto v = text::ParseDouble(a[i].toStdString());
  if (!v || !std::isfinite(*v)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     std::string(what) + ": '" + a[i].toStdString() + "' is not a number");
  }
  return *v;
}

}  // namespace

int RunRig(const QStringList& arguments) {
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral(
      "Bench checks of a rig. Actions run in order in one session: status, home, "
      "move PITCH YAW (stage deg), flow ALPHA BETA (flow deg), stop, sample SECONDS."));
  parser.addOption({QStringLiteral("config"), QStringLiteral("Rig configuration (JSON)."),
                    QStringLiteral("RIG.json")});
  parser.addOption({QStringLiteral("simulated"),
                    QStringLiteral("Run against the in-process simulated rig (virtual time).")});
  parser.addOption({QStringLiteral("json"), QStringLiteral("Print one JSON object per action.")});
  parser.addPositionalArgument(QStringLiteral("actions"), QStringLiteral("What to do."));
  parser.addHelpOption();
  // Options end at the first action, so "move -5 3" reads -5 as a number, not an option.
  parser.setOptionsAfterPositionalArgumentsMode(QCommandLineParser::ParseAsPositionalArguments);
  QStringList argv = arguments;
  argv[0] = QStringLiteral("probecal rig");
  if (!parser.parse(argv)) return FailUsage("rig", parser.errorText());
  if (parser.isSet(QStringLiteral("help"))) {
    std::fputs(qPrintable(parser.helpText()), stdout);
    return kExitOk;
  }
  const QStringList actions = parser.positionalArguments();
  if (!parser.isSet(QStringLiteral("config")))
    return FailUsage("rig", QStringLiteral("--config is required"));
  if (actions.isEmpty()) return FailUsage("rig", QStringLiteral("no action given"));
  // Every action and its numbers are checked before the rig is opened: a typo in the third
  // action must not leave the stage moved by the first two.
  for (int i = 0; i < actions.size(); ++i) {
    const QString a = actions[i];
    if (a == QStringLiteral("move") || a == QStringLiteral("flow")) {
      for (int k = 1; k <= 2; ++k) {
        auto v = Number(actions, i + k, qPrintable(a));
        if (!v) return Fail("rig", v.error());
      }
      i += 2;
    } else if (a == QStringLiteral("sample")) {
      auto seconds = Number(actions, ++i, "sample");
      if (!seconds) return Fail("rig", seconds.error());
      if (!(*seconds > 0.0 && *seconds <= kMaxSampleSeconds)) {
        return FailUsage(
            "rig", QStringLiteral("sample SECONDS must lie in (0, %1]").arg(kMaxSampleSeconds));
      }
    } else if (a != QStringLiteral("status") && a != QStringLiteral("home") &&
               a != QStringLiteral("stop")) {
      return FailUsage("rig", QStringLiteral("unknown action '%1'").arg(a));
    }
  }
  auto config = traverse::ReadRigConfig(parser.value(QStringLiteral("config")).toStdString());
  if (!config) return Fail("rig", config.error());

  std::shared_ptr<Clock> clock;
  std::unique_ptr<traverse::SimulatedRig> sim;
  traverse::RigConfig effective = *config;
  if (parser.isSet(QStringLiteral("simulated"))) {
    clock = std::make_shared<VirtualClock>();
    traverse::SimulatedRigOptions o;
    o.rig = *config;
    auto started = traverse::SimulatedRig::Start(o, clock);
    if (!started) return Fail("rig", started.error(), kExitFailure);
    sim = std::move(*started);
    effective = sim->config();
  } else {
    clock = std::make_shared<SteadyClock>();
  }
  auto rig = traverse::OpenRig(effective, clock);
  if (!rig) return Fail("rig", rig.error(), kExitFailure);
  if (auto ok = rig->traverse->Connect(); !ok) return Fail("rig", ok.error(), kExitFailure);
  bool scanner_ready = false;
  const bool json = parser.isSet(QStringLiteral("json"));
  for (int i = 0; i < actions.size(); ++i) {
    const QString a = actions[i];
    Status ok;
    nlohmann::json out;
    if (a == QStringLiteral("status")) {
      auto st = rig->traverse->QueryStatus();
      if (!st) return Fail("rig", st.error(), kExitFailure);
      out = {{"action", "status"}, {"status", StatusJson(*st)}};
      if (!json) PrintStatus(out["status"]);
    } else if (a == QStringLiteral("home")) {
      ok = rig->traverse->Home();
      out = {{"action", "home"}};
      if (ok && !json) std::printf("home: both axes referenced\n");
    } else if (a == QStringLiteral("move") || a == QStringLiteral("flow")) {
      auto first = Number(actions, i + 1, qPrintable(a));
      auto second = Number(actions, i + 2, qPrintable(a));
      if (!first) return Fail("rig", first.error());
      if (!second) return Fail("rig", second.error());
      i += 2;
      ok = a == QStringLiteral("move") ? rig->traverse->MoveToStage({*first, *second})
                                       : rig->traverse->MoveToFlow(*first, *second);
      out = {{"action", a.toStdString()}, {"target", {*first, *second}}};
      if (ok && !json) std::printf("%s: at %.3f, %.3f deg\n", qPrintable(a), *first, *second);
    } else if (a == QStringLiteral("stop")) {
      ok = rig->traverse->Stop();
      out = {{"action", "stop"}};
      if (ok && !json) std::printf("stop: sent\n");
    } else if (a == QStringLiteral("sample")) {
      auto seconds = Number(actions, ++i, "sample");
      if (!seconds) return Fail("rig", seconds.error());
      if (!scanner_ready) {
        if (auto c = rig->scanner->Connect(); !c) return Fail("rig", c.error(), kExitFailure);
        if (auto c = rig->scanner->Configure(rig->scan); !c)
          return Fail("rig", c.error(), kExitFailure);
        scanner_ready = true;
      }
      auto s = traverse::SampleRig(*rig, *seconds);
      if (!s) return Fail("rig", s.error(), kExitFailure);
      out = {{"action", "sample"}, {"sample", SampleJson(*s, rig->scan.rate_hz)}};
      if (!json) PrintSample(out["sample"]);
    } else {
      return FailUsage("rig", QStringLiteral("unknown action '%1'").arg(a));
    }
    // A target the rig refuses (soft limits, not homed) is bad input: exit 2; the rig failing is 1.
    if (!ok) {
      return Fail("rig", ok.error(),
                  ok.error().code == ErrorCode::kInvalidArgument ? kExitBadInput : kExitFailure);
    }
    if (json) {
      std::printf("%s\n", out.dump().c_str());
      std::fflush(stdout);  // one line per action as it happens, also through a pipe
    }
  }
  return kExitOk;
}

}  // namespace probecal::app
