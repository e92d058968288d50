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
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("not homed"), std::string::npos) << r.err;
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

// Two processes, as in the lab: simulate-rig serves, rig connects through the written config.
TEST_F(Cli, RigTalksToASimulateRigProcess) {
  int pipe_fd[2];
  ASSERT_EQ(::pipe(pipe_fd), 0);
  const std::string config = Path("sim.json");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::dup2(pipe_fd[1], STDOUT_FILENO);
    ::close(pipe_fd[0]);
    ::execl(PROBECAL_EXE, PROBECAL_EXE, "simulate-rig", "--write-config", config.c_str(),
            "--duration", "120", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(pipe_fd[1]);
  // Block until the server says it is ready (it writes the config before that line).
  FILE* out = ::fdopen(pipe_fd[0], "r");
  std::string text;
  char line[512];
  while (std::fgets(line, sizeof line, out) != nullptr) {
    text += line;
    if (std::string(line) == "ready\n") break;
  }
  ASSERT_NE(text.find("ready"), std::string::npos) << text;
  for (int session = 0; session < 2; ++session) {  // the server accepts a new client each time
    const CommandResult r = Probecal("rig --config '" + config + "' --json status");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto lines = JsonLines(r.out);
    ASSERT_EQ(lines.size(), 1U);
    // A fresh connection never trusts an earlier homing.
    EXPECT_FALSE(lines[0]["status"]["pitch"]["homed"].get<bool>());
  }
  ::kill(pid, SIGTERM);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  std::fclose(out);
}

}  // namespace
