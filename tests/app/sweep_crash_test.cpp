// Issue #4 acceptance 1, crash safety: a simulated-rig sweep process is killed with SIGKILL at
// 20 random moments (after a random number of its progress events, while it works on the next),
// and 5 more times inside the SQLite transaction of a point commit
// (PROBECAL_CRASH_IN_COMMIT makes the process kill itself there), and resumed each time. The
// database then holds every planned point exactly once, passes PRAGMA integrity_check, and the
// fitted calibration equals that of an uninterrupted sweep with the same simulator seed.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <numeric>
#include <random>

#include "cli_fixture.hpp"
#include "probecal/calibration/probe_store.hpp"

namespace {

using probecal::cli_test::Cli;
using probecal::cli_test::CommandResult;

const std::string kLabRig =
    std::string(PROBECAL_SOURCE_DIR) + "/resources/rigs/lab-vxm-dsa3217.json";

constexpr const char* kPlan = R"({
  "schema": "probecal.sweep-plan", "schema_version": 1, "name": "crash test",
  "grid": {"pitch_deg": {"from": -12, "to": 12, "step": 4},
           "yaw_deg": {"from": -12, "to": 12, "step": 4}},
  "settle": {"mode": "fixed", "time_s": 0.5}, "dwell": {"mode": "fixed", "time_s": 1.0},
  "reference_every": 10,
  "validation": {"pitch_deg": {"from": -9, "to": 9, "step": 9},
                 "yaw_deg": {"from": -9, "to": 9, "step": 18}},
  "tunnel": {"reading_s": 0.5}, "zero": {"before": true, "after": true, "time_s": 1}
})";

struct Child {
  pid_t pid = -1;
  FILE* out = nullptr;
};

// Starts probecal with `args`, stdout on a pipe, and `env` (NAME=VALUE) added.
Child Spawn(const std::vector<std::string>& args, const std::string& env = {}) {
  int fd[2];
  if (::pipe(fd) != 0) return {};
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(fd[1], STDOUT_FILENO);
    ::close(fd[0]);
    if (!env.empty()) ::putenv(const_cast<char*>(env.c_str()));
    std::vector<char*> argv{const_cast<char*>(PROBECAL_EXE)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(PROBECAL_EXE, argv.data());
    ::_exit(127);
  }
  ::close(fd[1]);
  return {pid, ::fdopen(fd[0], "r")};
}

// Reads lines until one starts with `prefix` (or EOF); returns it.
std::string ReadUntil(FILE* f, const std::string& prefix) {
  char line[1024];
  while (std::fgets(line, sizeof line, f) != nullptr) {
    if (std::string(line).rfind(prefix, 0) == 0) return line;
  }
  return {};
}

int Reap(Child& c, bool* killed) {
  int status = 0;
  ::waitpid(c.pid, &status, 0);
  std::fclose(c.out);
  *killed = WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Every number of two JSON values, pairwise: the largest absolute difference (-1: shapes differ).
double LargestDifference(const nlohmann::json& a, const nlohmann::json& b) {
  if (a.type() != b.type() && !(a.is_number() && b.is_number())) return -1.0;
  if (a.is_number()) return std::abs(a.get<double>() - b.get<double>());
  double worst = 0.0;
  if (a.is_array() || a.is_object()) {
    if (a.size() != b.size()) return -1.0;
    for (auto it = a.begin(); it != a.end(); ++it) {
      const nlohmann::json& other =
          a.is_array() ? b[static_cast<std::size_t>(std::distance(a.begin(), it))] : b.at(it.key());
      const double d = LargestDifference(*it, other);
      if (d < 0.0) return d;
      worst = std::max(worst, d);
    }
  }
  return worst;
}

TEST_F(Cli, SweepSurvivesSigkillAndResumesToTheSameCalibration) {
  Write("plan.json", kPlan);
  const std::string common = " --rig '" + kLabRig + "' --plan '" + Path("plan.json") +
                             "' --probe Kirk --simulated --seed 9";
  // The uninterrupted reference.
  ASSERT_EQ(Probecal("probe add Kirk --db '" + Path("whole.db") + "'").code, 0);
  const CommandResult whole = Probecal("sweep" + common + " --db '" + Path("whole.db") + "'");
  ASSERT_EQ(whole.code, 0) << whole.err;

  ASSERT_EQ(Probecal("probe add Kirk --db '" + Path("crash.db") + "'").code, 0);
  std::mt19937_64 rng(2026);
  std::uniform_int_distribution<int> moment(0, 3);  // events of the run to let pass first
  std::uniform_int_distribution<int> commit(1, 3);
  const std::string db = Path("crash.db");
  std::string sweep_id;
  int kills = 0, commit_crashes = 0, runs = 0;
  while (kills < 20 || commit_crashes < 5) {
    ASSERT_LT(++runs, 200) << "the sweep finished before it was killed often enough";
    std::vector<std::string> args;
    if (sweep_id.empty()) {
      args = {"sweep", "--rig",       kLabRig,  "--plan", Path("plan.json"), "--probe",
              "Kirk",  "--simulated", "--seed", "9",      "--events",        "--db",
              db};
    } else {
      args = {"sweep", "--resume", sweep_id, "--events", "--db", db};
    }
    const bool in_commit = kills >= 4 && commit_crashes < 5 && runs % 4 == 0;
    Child c = Spawn(args, in_commit ? "PROBECAL_CRASH_IN_COMMIT=" + std::to_string(commit(rng))
                                    : std::string());
    ASSERT_GT(c.pid, 0);
    // The first event names the sweep (stdout carries JSON only with --events, issue 17).
    const std::string line = ReadUntil(c.out, "{\"event\":\"sweep\"");
    if (sweep_id.empty()) {
      ASSERT_FALSE(line.empty());
      sweep_id = std::to_string(nlohmann::json::parse(line)["sweep_id"].get<long long>());
    }
    if (!in_commit) {
      // A random moment of the run: after a random number of its events (stages and points),
      // while it goes on with the next one.
      for (int k = moment(rng); k > 0 && !ReadUntil(c.out, "{").empty(); --k) {
      }
      ::kill(c.pid, SIGKILL);
    }
    bool killed = false;
    const int code = Reap(c, &killed);
    if (killed) {
      (in_commit ? commit_crashes : kills) += 1;
    } else {
      ASSERT_EQ(code, 0) << "run " << runs << " ended with exit code " << code;
      FAIL() << "the sweep completed after " << kills << " kills; kill moments too late";
    }
  }
  const CommandResult last = Probecal("sweep --resume " + sweep_id + " --db '" + db + "'");
  ASSERT_EQ(last.code, 0) << last.err;

  auto store = probecal::calibration::ProbeStore::Open(db);
  ASSERT_TRUE(store) << store.error().ToString();
  auto integrity = store->IntegrityCheck();
  ASSERT_TRUE(integrity);
  EXPECT_EQ(*integrity, "ok");
  auto record = store->GetSweep(std::stoll(sweep_id));
  ASSERT_TRUE(record);
  auto points = store->LoadPoints(record->id);
  ASSERT_TRUE(points);
  ASSERT_EQ(static_cast<int>(points->size()), record->planned_points);
  for (std::size_t i = 0; i < points->size(); ++i)
    EXPECT_EQ((*points)[i].index, static_cast<int>(i));
  auto zeros = store->LoadZeros(record->id);
  ASSERT_TRUE(zeros);
  EXPECT_EQ(zeros->size(), 2U);  // before and after, each once

  // The same calibration from both databases.
  const CommandResult fa = Probecal("fit --probe Kirk --db '" + Path("whole.db") + "' -o '" +
                                    Path("whole.cal.json") + "' --json");
  const CommandResult fb =
      Probecal("fit --probe Kirk --db '" + db + "' -o '" + Path("crash.cal.json") + "' --json");
  ASSERT_EQ(fa.code, 0) << fa.err;
  ASSERT_EQ(fb.code, 0) << fb.err;
  const auto a = nlohmann::json::parse(probecal::ReadFileBytes(Path("whole.cal.json")).value());
  const auto b = nlohmann::json::parse(probecal::ReadFileBytes(Path("crash.cal.json")).value());
  const double coefficients = LargestDifference(a.at("speeds"), b.at("speeds"));
  const double validation = LargestDifference(a.at("validation"), b.at("validation"));
  EXPECT_GE(coefficients, 0.0) << "the two calibrations differ in shape";
  EXPECT_LT(coefficients, 1e-6) << "largest difference of a calibration number";
  EXPECT_GE(validation, 0.0);
  EXPECT_LT(validation, 1e-6);
  std::printf("kills %d + %d in a commit over %d runs; largest calibration difference %.3g\n",
              kills, commit_crashes, runs, coefficients);
}

}  // namespace
