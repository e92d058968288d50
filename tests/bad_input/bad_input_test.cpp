// The bad-input suite (issue 17): runs every case of tests/bad_input/cases/*.cases against the
// real `probecal` executable in a fresh folder, under a 4 GB `ulimit -v` (Release builds; the
// sanitizers reserve more address space than that) and a hang guard, and checks the exit code,
// that the message names what it must, that no crash or library noise reached stderr, and that
// nothing in the folder was created, changed, replaced or removed (inputs, outputs, temporaries,
// libraries, device nodes). `--markdown` prints the docs table (docs/bad-input.md keeps it).
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "bad_input_case.hpp"

namespace fs = std::filesystem;
using probecal::bad_input::Case;

namespace {

const fs::path kSource = PROBECAL_SOURCE_DIR;
const fs::path kCases = kSource / "tests/bad_input/cases";

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

int Shell(const std::string& command) {
  const int status = std::system(command.c_str());
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
}

// Shared inputs, made once per process on first use by a case that names them.
class Fixtures {
 public:
  static Fixtures& Get() {
    static Fixtures f;
    return f;
  }
  // The environment assignments for a case whose text mentions the variables.
  std::string EnvFor(const Case& c) {
    const std::lock_guard lock(mutex_);
    const std::string text = c.setup + "\n" + c.run;
    auto uses = [&](const char* var) {
      return text.find(std::string("$") + var) != std::string::npos;
    };
    if (uses("CAL") || uses("DB")) Make("cal.json", "fit --pcf " + Quote(Pcf()) + " -o cal.json");
    if (uses("DB")) {
      Make("lab.db", "probe add Kirk --serial 16328-11 --db lab.db && probecal import pcf " +
                         Quote(Pcf()) +
                         " --probe Kirk --db lab.db && probecal fit --probe Kirk "
                         "--db lab.db");
    }
    if (uses("FLIGHT")) {
      Make("flight", "simulate-flight --scenario " +
                         Quote((kSource / "resources/flights/orbit-laminar.json").string()) +
                         " --duration 100 --seed 3 -o flight");
    }
    std::string env =
        "PROBECAL=" + Quote(PROBECAL_EXE) + " DATA=" + Quote(PROBECAL_TEST_DATA_DIR) +
        " SRC=" + Quote(kSource.string()) + " PCF=" + Quote(Pcf()) +
        " RIG=" + Quote((kSource / "resources/rigs/lab-vxm-dsa3217.json").string()) +
        " PLAN=" + Quote((kSource / "resources/plans/demo-coarse.json").string()) + " BIN=" +
        Quote(std::string(PROBECAL_TEST_DATA_DIR) +
              "/flight/ardupilot/test_log_centre_position.BIN") +
        " ULG=" + Quote(std::string(PROBECAL_TEST_DATA_DIR) + "/flight/px4/sample.ulg");
    env += " CAL=" + Quote((dir_ / "cal.json").string()) +
           " DB=" + Quote((dir_ / "lab.db").string()) +
           " FLIGHT=" + Quote((dir_ / "flight").string());
    return env;
  }
  static std::string Pcf() {
    return std::string(PROBECAL_TEST_DATA_DIR) +
           "/calibration/aeroprobe-nasa-16328/16328-11/16328-11_M150.csv";
  }
  ~Fixtures() { fs::remove_all(dir_); }

 private:
  Fixtures()
      : dir_(fs::temp_directory_path() / ("probecal-bad-input-" + std::to_string(::getpid()))) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void Make(const std::string& name, const std::string& args) {
    if (fs::exists(dir_ / name)) return;
    const std::string cmd = "cd " + Quote(dir_.string()) + " && probecal() { " +
                            Quote(PROBECAL_EXE) + " \"$@\"; } && probecal " + args +
                            " >/dev/null 2>fixture.err";
    if (Shell("bash -c " + Quote(cmd)) != 0) {
      std::fprintf(stderr, "fixture %s failed: %s\n", name.c_str(),
                   ReadAll(dir_ / "fixture.err").c_str());
      std::exit(1);
    }
  }
  std::mutex mutex_;
  fs::path dir_;
};

// What a folder holds: per path its type, permissions, inode and content (or link target).
using Snapshot = std::map<std::string, std::string>;

Snapshot Take(const fs::path& root) {
  Snapshot s;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator();
       ++it) {
    struct stat st {};
    if (::lstat(it->path().c_str(), &st) != 0) continue;
    std::ostringstream d;
    d << "mode " << std::oct << st.st_mode << std::dec << " ino " << st.st_ino;
    if (S_ISREG(st.st_mode)) {
      d << " size " << st.st_size << " fnv " << std::hash<std::string>{}(ReadAll(it->path()));
    } else if (S_ISLNK(st.st_mode)) {
      d << " -> " << fs::read_symlink(it->path()).string();
    } else if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)) {
      d << " rdev " << st.st_rdev;
    }
    s[fs::relative(it->path(), root).string()] = d.str();
  }
  return s;
}

bool MayChange(const Case& c, const std::string& path) {
  for (const auto& p : c.may_change) {
    if (path == p || path.starts_with(p + "/")) return true;
  }
  return false;
}

class BadInput : public ::testing::TestWithParam<Case> {};

TEST_P(BadInput, RefusedCleanly) {
  const Case& c = GetParam();
  SCOPED_TRACE(c.origin + " [" + c.name + "]");
  const fs::path root =
      fs::temp_directory_path() / ("probecal-bad-input-case-" + std::to_string(::getpid()));
  const fs::path work = root / "work";
  fs::remove_all(root);
  fs::create_directories(work);
  const std::string env =
      "env -u DISPLAY -u WAYLAND_DISPLAY -u XDG_RUNTIME_DIR "
      "QT_QPA_PLATFORM=offscreen " +
      Fixtures::Get().EnvFor(c);
  const std::string prelude =
      "set -u; cd " + Quote(work.string()) + "; probecal() { \"$PROBECAL\" \"$@\"; }\n";
  if (!c.setup.empty()) {
    const int rc = Shell(env + " bash -c " + Quote(prelude + "set -e\n" + c.setup) + " >" +
                         Quote((root / "setup.out").string()) + " 2>&1");
    if (rc == 77) GTEST_SKIP() << "setup: " << ReadAll(root / "setup.out");
    ASSERT_EQ(rc, 0) << "setup failed: " << ReadAll(root / "setup.out");
  }
  const Snapshot before = Take(work);
#if defined(__SANITIZE_ADDRESS__)
  const bool limit = false;
  const double slow = 4.0;
#else
  const bool limit = c.memory_limit;
  const double slow = 1.0;
#endif
  const std::string script = prelude + (limit ? "ulimit -v 4000000\n" : "") + c.run + "\n";
  const int code = Shell(env + " timeout -k 5 " + std::to_string(c.timeout_s * slow) + " bash -c " +
                         Quote(script) + " >" + Quote((root / "out").string()) + " 2>" +
                         Quote((root / "err").string()) + " </dev/null");
  const std::string out = ReadAll(root / "out"), err = ReadAll(root / "err");
  std::vector<std::string> problems;
  if (code == 124)
    problems.push_back("hung (killed after " + std::to_string(c.timeout_s * slow) + " s)");
  if (code != c.exit_code) {
    problems.push_back("exit " + std::to_string(code) + ", expected " +
                       std::to_string(c.exit_code));
  }
  for (const auto& w : c.stderr) {
    if (err.find(w) == std::string::npos) problems.push_back("stderr lacks '" + w + "'");
  }
  for (const auto& w : c.stdout) {
    if (out.find(w) == std::string::npos) problems.push_back("stdout lacks '" + w + "'");
  }
  for (const char* noise : {"terminate called", "Sanitizer", "runtime error:", "Aborted",
                            "InitGoogleLogging", "XDG_RUNTIME_DIR", "core dumped"}) {
    if (err.find(noise) != std::string::npos)
      problems.push_back(std::string("stderr has '") + noise + "'");
  }
  const Snapshot after = Take(work);
  for (const auto& [path, was] : before) {
    if (MayChange(c, path)) continue;
    const auto it = after.find(path);
    if (it == after.end())
      problems.push_back("removed: " + path);
    else if (it->second != was)
      problems.push_back("changed or replaced: " + path);
  }
  for (const auto& [path, now] : after) {
    if (!before.contains(path) && !MayChange(c, path)) problems.push_back("created: " + path);
  }
  if (!problems.empty()) {
    std::string list;
    for (const auto& p : problems) list += "  - " + p + "\n";
    ADD_FAILURE() << c.name << ":\n"
                  << list << "stderr: " << err.substr(0, 1500)
                  << "\nstdout: " << out.substr(0, 500);
  }
  fs::remove_all(root);
}

std::vector<Case> AllCases() {
  static const std::vector<Case> cases = probecal::bad_input::LoadCases(kCases);
  return cases;
}

std::string TestName(const ::testing::TestParamInfo<Case>& info) {
  std::string n;
  for (char ch : info.param.name) n += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(Cases, BadInput, ::testing::ValuesIn(AllCases()), TestName);

// docs/bad-input.md holds the table of every case between its markers, as --markdown prints it.
TEST(BadInputDocs, TableIsCurrent) {
  const std::string doc = ReadAll(kSource / "docs/bad-input.md");
  const std::string begin = "<!-- cases: begin -->\n", end = "<!-- cases: end -->";
  const auto b = doc.find(begin), e = doc.find(end);
  ASSERT_NE(b, std::string::npos);
  ASSERT_NE(e, std::string::npos);
  EXPECT_TRUE(doc.substr(b + begin.size(), e - b - begin.size()) ==
              probecal::bad_input::MarkdownTable(AllCases()))
      << "docs/bad-input.md's table differs from the cases: run probecal_bad_input_tests "
         "--markdown and paste its output between the markers";
  EXPECT_GE(AllCases().size(), 150U) << "issue 17 asks for at least 150 cases";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::string(argv[1]) == "--markdown") {
    std::fputs(probecal::bad_input::MarkdownTable(AllCases()).c_str(), stdout);
    return 0;
  }
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
