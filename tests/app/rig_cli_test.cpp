// `probecal rig` and `probecal simulate-rig` end to end (issue #3): bench actions on the
// in-process simulated rig in virtual time, the safety refusals and bad-configuration errors, and
// a second process driving the rig that `simulate-rig` serves on a pseudo-terminal and TCP.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_fixture.hpp"
#include "probecal/traverse/rig_config.hpp"

namespace {

using probecal::cli_test::Cli;
using probecal::cli_test::CommandResult;

const std::string kLabRig =
    std::string(PROBECAL_SOURCE_DIR) + "/resources/rigs/lab-vxm-dsa3217.json";
const std::string kPcf = std::string(PROBECAL_TEST_DATA_DIR) +
                         "/calibration/aeroprobe-nasa-16328/16328-11/16328-11_M150.csv";

std::vector<nlohmann::json> JsonLines(const std::string& text) {
  std::vector<nlohmann::json> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) out.push_back(nlohmann::json::parse(line));
  }
  return out;
}

TEST_F(Cli, RigBenchActionsOnTheSimulatedRig) {
  const CommandResult r =
      Probecal("rig --config '" + kLabRig + "' --simulated --json home move -5 3 sample 1 status");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto lines = JsonLines(r.out);
  ASSERT_EQ(lines.size(), 4U) << r.out;
  EXPECT_EQ(lines[0]["action"], "home");
  EXPECT_EQ(lines[1]["action"], "move");
  const auto& sample = lines[2]["sample"];
  EXPECT_EQ(sample["frames"], 100);  // 1 s at the lab rig's 100 Hz
  EXPECT_EQ(sample["missing_frames"], 0);
  EXPECT_FALSE(sample["gap"].get<bool>());
  // The centre hole sees about the dynamic pressure near zero incidence.
  EXPECT_NEAR(sample["holes"]["P1"]["mean_pa"].get<double>() / sample["q"]["mean_pa"].get<double>(),
              1.0, 0.1);
  const auto& st = lines[3]["status"];
  EXPECT_TRUE(st["pitch"]["homed"].get<bool>());
  EXPECT_TRUE(st["yaw"]["homed"].get<bool>());
  EXPECT_NEAR(st["pitch"]["position_deg"].get<double>(), -5.0, 0.05);
  EXPECT_NEAR(st["yaw"]["position_deg"].get<double>(), 3.0, 0.05);
  EXPECT_FALSE(st["halted"].get<bool>());
}

TEST_F(Cli, RigRefusesToMoveBeforeHoming) {
  const CommandResult r = Probecal("rig --config '" + kLabRig + "' --simulated move 1 1");
  EXPECT_EQ(r.code, 2);  // a refused target is bad input (issue 17)
  EXPECT_NE(r.err.find("not homed"), std::string::npos) << r.err;
}

// Issue 23: before homing no position is claimed: null in --json (and the flow angles with
// them), "unknown" in the text, with the controller's raw count beside it.
TEST_F(Cli, RigStatusBeforeHomingShowsNoPosition) {
  const CommandResult j = Probecal("rig --config '" + kLabRig + "' --simulated --json status");
  ASSERT_EQ(j.code, 0) << j.err;
  const auto lines = JsonLines(j.out);
  ASSERT_EQ(lines.size(), 1U) << j.out;
  const auto& st = lines[0]["status"];
  for (const char* axis : {"pitch", "yaw"}) {
    EXPECT_FALSE(st[axis]["homed"].get<bool>());
    EXPECT_TRUE(st[axis]["position_deg"].is_null()) << st.dump();
    EXPECT_TRUE(st[axis]["position_steps"].is_number_integer());
  }
  EXPECT_TRUE(st["alpha_deg"].is_null());
  EXPECT_TRUE(st["beta_deg"].is_null());
  const CommandResult t = Probecal("rig --config '" + kLabRig + "' --simulated status");
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_NE(t.out.find("pitch   unknown"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("NOT HOMED"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("alpha   unknown"), std::string::npos) << t.out;
}

// Issue 23: `probecal gui --rig RIG.json`; a missing file is named, exit 2, nothing created.
TEST_F(Cli, GuiRigOptionNamesAMissingFile) {
  // (The offscreen platform: the display check comes first.)
  const CommandResult r =
      Probecal("gui --rig '" + Path("no-such-rig.json") + "' --db '" + Path("lib.db") + "'",
               "QT_QPA_PLATFORM=offscreen");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no-such-rig.json"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(Path("lib.db")));
}

TEST_F(Cli, RigRefusesTargetsOutsideTheSoftLimits) {
  const CommandResult r = Probecal("rig --config '" + kLabRig + "' --simulated home move 40 0");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("pitch"), std::string::npos) << r.err;
}

TEST_F(Cli, RigBadConfigNamesTheFileAndField) {
  std::string text = probecal::ReadFileBytes(kLabRig).value();
  const std::string good = "\"steps_per_degree\": 27.7778";
  const auto at = text.find(good);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, good.size(), "\"steps_per_degree\": -27.7778");  // negative: invalid
  Write("bad.json", text);
  const CommandResult r = Probecal("rig --config '" + Path("bad.json") + "' --simulated status");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("steps_per_degree"), std::string::npos) << r.err;

  EXPECT_EQ(Probecal("rig --config '" + kLabRig + "' --simulated dance").code, 2);
  EXPECT_EQ(Probecal("rig --config '" + kLabRig + "' --simulated move 1").code, 2);
  EXPECT_EQ(Probecal("rig --simulated status").code, 2);
}

TEST_F(Cli, SimulateRigWritesAConfigurationThatPointsAtItsPorts) {
  for (const std::string& args :
       {std::string("--controller vxm --scanner dsa3217"),
        std::string("--controller grbl --scanner streamer --probe '") + kPcf + "'"}) {
    const CommandResult r = Probecal("simulate-rig " + args + " --duration 0 --write-config '" +
                                     Path("sim.json") + "'");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("SIMULATED"), std::string::npos);
    auto config = probecal::traverse::ReadRigConfig(Path("sim.json"));
    ASSERT_TRUE(config) << config.error().message;
    EXPECT_EQ(config->traverse.port.rfind("tty:/dev/pts/", 0), 0U) << config->traverse.port;
    EXPECT_NE(r.out.find(config->traverse.port), std::string::npos);
    EXPECT_NE(r.out.find(config->scanner.port), std::string::npos);
  }
  EXPECT_EQ(Probecal("simulate-rig --controller abc --duration 0").code, 2);
  const CommandResult missing = Probecal("simulate-rig --probe nothere.csv --duration 0");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("nothere.csv"), std::string::npos);
}

// Two processes, as in the lab: simulate-rig serves, rig connects through the written config;
// faults are injected through simulate-rig's console on stdin.
TEST_F(Cli, RigTalksToASimulateRigProcess) {
  int to_child[2], from_child[2];
  ASSERT_EQ(::pipe(to_child), 0);
  ASSERT_EQ(::pipe(from_child), 0);
  const std::string config = Path("sim.json");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::dup2(to_child[0], STDIN_FILENO);
    ::dup2(from_child[1], STDOUT_FILENO);
    ::close(to_child[1]);
    ::close(from_child[0]);
    ::execl(PROBECAL_EXE, PROBECAL_EXE, "simulate-rig", "--write-config", config.c_str(),
            "--duration", "120", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(to_child[0]);
  ::close(from_child[1]);
  FILE* out = ::fdopen(from_child[0], "r");
  FILE* in = ::fdopen(to_child[1], "w");
  // Blocks until the line arrives (every line is flushed by the server); no sleeps.
  auto read_until = [&](const std::string& prefix) {
    std::string text;
    char line[512];
    while (std::fgets(line, sizeof line, out) != nullptr) {
      text += line;
      if (std::string(line).rfind(prefix, 0) == 0) break;
    }
    return text;
  };
  auto console = [&](const std::string& command) {
    std::fputs((command + "\n").c_str(), in);
    std::fflush(in);
    return read_until("ok");
  };
  ASSERT_NE(read_until("ready").find("ready"), std::string::npos);
  for (int session = 0; session < 2; ++session) {  // the server accepts a new client each time
    const CommandResult r = Probecal("rig --config '" + config + "' --json status");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto lines = JsonLines(r.out);
    ASSERT_EQ(lines.size(), 1U);
    // A fresh connection never trusts an earlier homing.
    EXPECT_FALSE(lines[0]["status"]["pitch"]["homed"].get<bool>());
  }
  EXPECT_NE(console("fault no-reply").find("ok fault no-reply"), std::string::npos);
  const auto port = probecal::traverse::ReadRigConfig(config).value().traverse.port;
  const CommandResult silent = Probecal("rig --config '" + config + "' status");
  EXPECT_EQ(silent.code, 1);
  EXPECT_NE(silent.err.find(port.substr(port.find(':') + 1)), std::string::npos) << silent.err;
  EXPECT_NE(console("clear").find("ok clear"), std::string::npos);
  EXPECT_EQ(Probecal("rig --config '" + config + "' status").code, 0);
  std::fputs("quit\n", in);
  std::fclose(in);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  std::fclose(out);
}

// SIGTERM stops the server cleanly (bounded shutdown, exit code 0).
TEST_F(Cli, SimulateRigStopsOnSigterm) {
  int from_child[2];
  ASSERT_EQ(::pipe(from_child), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::dup2(from_child[1], STDOUT_FILENO);
    ::close(from_child[0]);
    ::execl(PROBECAL_EXE, PROBECAL_EXE, "simulate-rig", "--scanner", "streamer", "--duration",
            "120", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(from_child[1]);
  FILE* out = ::fdopen(from_child[0], "r");
  char line[512];
  bool ready = false;
  while (!ready && std::fgets(line, sizeof line, out) != nullptr) {
    ready = std::string(line) == "ready\n";
  }
  ASSERT_TRUE(ready);
  ::kill(pid, SIGTERM);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  std::fclose(out);
}

}  // namespace
