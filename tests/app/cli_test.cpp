// The `probecal` executable end to end: the fit summary, apply reproducing the fit's validation
// (issue #2 acceptance 2), and bad input giving exit code 2, file:line and no output file.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_fixture.hpp"
#include "probecal/calibration/pressure_table.hpp"
#include "probecal/core/delimited_text.hpp"
#include "probecal/core/file_io.hpp"
#include "probecal/core/statistics.hpp"

namespace fs = std::filesystem;

namespace {

using probecal::cli_test::Cli;
using probecal::cli_test::CommandResult;

const std::string kPcf = std::string(PROBECAL_TEST_DATA_DIR) +
                         "/calibration/aeroprobe-nasa-16328/16328-11/16328-11_M150.csv";

TEST_F(Cli, FitJsonSummary) {
  const CommandResult r = Probecal("fit --pcf '" + kPcf + "' --json -o '" + Path("cal.json") + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* out : {"alpha_deg", "beta_deg", "q_rel"}) {
    for (const char* stat : {"rmse", "max", "p95"}) {
      EXPECT_TRUE(j["validation"][out][stat].is_number()) << out << "." << stat;
    }
  }
  EXPECT_EQ(j["n_fit"], 490);
  EXPECT_EQ(j["n_validation"], 95);
  EXPECT_TRUE(j["orders"]["beta_deg"].is_number_integer());
  EXPECT_TRUE(fs::exists(Path("cal.json")));
  EXPECT_LT(j["validation"]["alpha_deg"]["rmse"].get<double>(), 0.1);
}

// Acceptance 2: apply on the validation points of a fitted file reproduces the fit's numbers.
TEST_F(Cli, ApplyReproducesTheFitValidation) {
  for (const char* method : {"poly", "local"}) {
    const CommandResult fit = Probecal("fit --pcf '" + kPcf + "' --method " + method +
                                       " --json -o '" + Path("cal.json") + "'");
    ASSERT_EQ(fit.code, 0) << fit.err;
    const auto summary = nlohmann::json::parse(fit.out);
    const CommandResult exp =
        Probecal("pcf-export --pcf '" + kPcf + "' -o '" + Path("val.csv") + "'");
    ASSERT_EQ(exp.code, 0) << exp.err;
    const CommandResult app = Probecal("apply --calibration '" + Path("cal.json") + "' --input '" +
                                       Path("val.csv") + "' -o '" + Path("out.csv") + "'");
    ASSERT_EQ(app.code, 0) << app.err;

    // Read the output table back: truth columns passed through, estimates appended.
    const std::string bytes = probecal::ReadFileBytes(Path("out.csv")).value();
    const auto lines = probecal::text::SplitLines(bytes);
    const auto head = probecal::text::SplitFields(lines.at(0).text, ',');
    auto col = [&](const std::string& name) {
      const auto it = std::find(head.begin(), head.end(), name);
      EXPECT_NE(it, head.end()) << name;
      return static_cast<std::size_t>(it - head.begin());
    };
    const std::size_t at = col("alpha_true[deg]"), bt = col("beta_true[deg]"),
                      qt = col("q_true[Pa]"), ae = col("alpha[deg]"), be = col("beta[deg]"),
                      qe = col("q[Pa]");
    std::vector<double> ea, eb, eq;
    for (std::size_t i = 1; i < lines.size(); ++i) {
      const auto f = probecal::text::SplitFields(lines[i].text, ',');
      const auto num = [&](std::size_t k) { return *probecal::text::ParseDouble(f.at(k)); };
      ea.push_back(num(ae) - num(at));
      eb.push_back(num(be) - num(bt));
      eq.push_back(num(qe) / num(qt) - 1.0);
    }
    ASSERT_EQ(ea.size(), 95U);
    const auto& v = summary["validation"];
    EXPECT_NEAR(probecal::stats::RootMeanSquare(ea), v["alpha_deg"]["rmse"].get<double>(), 1e-12);
    EXPECT_NEAR(probecal::stats::RootMeanSquare(eb), v["beta_deg"]["rmse"].get<double>(), 1e-12);
    EXPECT_NEAR(probecal::stats::RootMeanSquare(eq), v["q_rel"]["rmse"].get<double>(), 1e-12);
  }
}

TEST_F(Cli, BadInputGivesExitTwoFileLineAndNoOutput) {
  ASSERT_EQ(Probecal("fit --pcf '" + kPcf + "' -o '" + Path("cal.json") + "'").code, 0);
  struct Case {
    const char* name;
    std::string text;
    std::string where;  // expected "file:line" fragment of the message
  };
  const std::string head = "P1[Pa],P2[Pa],P3[Pa],P4[Pa],P5[Pa]\n";
  const Case cases[] = {
      {"missing.csv", "P1[Pa],P2[Pa],P3[Pa],P4[Pa]\n1,2,3,4\n", "missing.csv:1:"},
      {"truncated.csv", head + "600,300,280,310,290\n600,300\n", "truncated.csv:3:"},
      {"text.csv", head + "600,300,abc,310,290\n", "text.csv:2:"},
      {"unit.csv", "P1[Pa],P2[Pa],P3[Pa],P4[Pa],P5[psf]\n1,2,3,4,5\n", "unit.csv:1:"},
      {"empty.csv", "", "empty.csv"},
  };
  for (const Case& c : cases) {
    Write(c.name, c.text);
    const std::string out = Path(std::string(c.name) + ".out");
    const CommandResult r = Probecal("apply --calibration '" + Path("cal.json") + "' --input '" +
                                     Path(c.name) + "' -o '" + out + "'");
    EXPECT_EQ(r.code, 2) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.where), std::string::npos) << c.name << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.name;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one error line: " << r.err;
  }
  // A broken PCF and a broken calibration file are reported the same way.
  Write("bad.pcf", "FileType=PCF\nNHL=2\n");
  CommandResult r = Probecal("fit --pcf '" + Path("bad.pcf") + "' -o '" + Path("x.json") + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad.pcf:"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Path("x.json")));
  Write("cal-bad.json", "{\"schema\": \"probecal.calibration\"}");
  Write("ok.csv", head + "600,300,280,310,290\n");
  r = Probecal("apply --calibration '" + Path("cal-bad.json") + "' --input '" + Path("ok.csv") +
               "' -o '" + Path("o.csv") + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("cal-bad.json"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Path("o.csv")));
}

TEST_F(Cli, UsageErrorsAndGate) {
  // No command opens the window; without a display that is a clear error, not a Qt abort.
  const std::string no_display =
      std::string("env -u DISPLAY -u WAYLAND_DISPLAY -u QT_QPA_PLATFORM '") + PROBECAL_EXE +
      "' 2>'" + Path("gui.err") + "'";
  const int status = std::system(no_display.c_str());
  EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 2);
  EXPECT_NE(probecal::ReadFileBytes(Path("gui.err")).value_or("").find("no display"),
            std::string::npos);
  EXPECT_EQ(Probecal("--help").code, 0);
  EXPECT_EQ(Probecal("frobnicate").code, 2);
  EXPECT_EQ(Probecal("fit").code, 2);
  EXPECT_EQ(Probecal("fit --pcf '" + kPcf + "' --order 12").code, 2);
  EXPECT_EQ(Probecal("fit --pcf '" + kPcf + "' --method cubist").code, 2);
  EXPECT_EQ(Probecal("fit --help").code, 0);
  // A missed acceptance gate: exit 3 and the calibration is not written.
  const CommandResult r =
      Probecal("fit --pcf '" + kPcf + "' --gate alpha_rmse=0.0001 -o '" + Path("cal.json") + "'");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.out.find("gate FAILED"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(Path("cal.json")));
}

}  // namespace
