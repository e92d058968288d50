// `probecal step-response` end to end: the simulator step test (writes a record, fits it, and the
// written file fits the same when read back), the bundled fixture, column choice, and bad input
// giving exit code 2 with file:line (or exit 1 when the fit cannot be trusted).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_fixture.hpp"
#include "probecal/core/step_response_fit.hpp"

namespace {

using probecal::cli_test::Cli;
using probecal::cli_test::CommandResult;

const std::string kFixture =
    std::string(PROBECAL_TEST_DATA_DIR) + "/step-response/simulated-fn60-zeta0.35.csv";

// A small noise-free step test at 5 kHz: 20 pre-trigger rows, then P1 = 100 Pa and P2 = 200 Pa
// steps of a 60 Hz, zeta 0.5 chain delayed by 2 ms; `bad_row` goes in after the sixth row.
std::string Table(const std::string& header, int rows, const std::string& bad_row = {}) {
  std::string s = header + "\n";
  for (int k = 0; k < rows; ++k) {
    const double t = (k - 20) * 2e-4;
    const double p = 100.0 * probecal::UnitStepResponse(t - 0.002, 60.0, 0.5);
    char line[96];
    std::snprintf(line, sizeof line, "%.7g,%.6f,%.6f\n", t, p, 2 * p);
    s += line;
    if (k == 5 && !bad_row.empty()) s += bad_row + "\n";
  }
  return s;
}

TEST_F(Cli, StepResponseSimulateWritesAndFits) {
  const CommandResult sim =
      Probecal("step-response --simulate 60,0.35 --rate 5000 --noise 0.5 --seed 3 --json -o '" +
               Path("sim.csv") + "'");
  ASSERT_EQ(sim.code, 0) << sim.err;
  const auto j = nlohmann::json::parse(sim.out);
  EXPECT_NEAR(j["natural_frequency_hz"].get<double>(), 60.0, 0.02 * 60.0);
  EXPECT_NEAR(j["damping_ratio"].get<double>(), 0.35, 0.02 * 0.35);
  EXPECT_NEAR(j["delay_s"].get<double>(), 0.002, 5e-5);
  EXPECT_GT(j["natural_frequency_sigma_hz"].get<double>(), 0.0);
  EXPECT_NEAR(j["gain"].get<double>(), 1.0, 0.01);
  EXPECT_TRUE(j["solver"]["converged"].get<bool>());
  EXPECT_EQ(j["simulated"]["seed"], 3);
  EXPECT_EQ(j["written"], Path("sim.csv"));
  ASSERT_TRUE(std::filesystem::exists(Path("sim.csv")));

  // Fitting the written file gives the same answer: the simulator fits what it writes.
  const CommandResult back = Probecal("step-response '" + Path("sim.csv") + "' --json");
  ASSERT_EQ(back.code, 0) << back.err;
  const auto k = nlohmann::json::parse(back.out);
  EXPECT_DOUBLE_EQ(k["natural_frequency_hz"].get<double>(),
                   j["natural_frequency_hz"].get<double>());
  EXPECT_DOUBLE_EQ(k["damping_ratio"].get<double>(), j["damping_ratio"].get<double>());
  EXPECT_EQ(k["samples"], j["samples"]);
  EXPECT_EQ(k["column"], "p[Pa]");
}

TEST_F(Cli, StepResponseFixtureTextReport) {
  const CommandResult r = Probecal("step-response '" + kFixture + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("natural frequency"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("damping ratio"), std::string::npos);
  EXPECT_NE(r.out.find("converged"), std::string::npos);
  EXPECT_EQ(r.out.find("warning"), std::string::npos) << r.out;
}

TEST_F(Cli, StepResponseColumnChoice) {
  Write("two.csv", Table("time[s],P1[Pa],P2[Pa]", 250));
  const CommandResult none = Probecal("step-response '" + Path("two.csv") + "'");
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.err.find(Path("two.csv") + ":1: 2 pressure columns (P1[Pa], P2[Pa])"),
            std::string::npos)
      << none.err;
  const CommandResult p2 = Probecal("step-response '" + Path("two.csv") + "' --column P2 --json");
  ASSERT_EQ(p2.code, 0) << p2.err;
  const auto j = nlohmann::json::parse(p2.out);
  EXPECT_EQ(j["column"], "P2[Pa]");
  EXPECT_NEAR(j["step_pa"].get<double>(), 200.0, 2.0);
}

TEST_F(Cli, StepResponseBadInputExitsTwoWithFileAndLine) {
  Write("nan.csv", Table("time[s],P1[Pa],P2[Pa]", 100, "0.5,nan,1"));
  const CommandResult nan = Probecal("step-response '" + Path("nan.csv") + "' --column P1");
  EXPECT_EQ(nan.code, 2);
  EXPECT_NE(nan.err.find(Path("nan.csv") + ":8: column 'P1[Pa]': 'nan' is not a finite number"),
            std::string::npos)
      << nan.err;

  Write("back.csv", Table("time[s],P1[Pa],P2[Pa]", 100, "-0.5,1,1"));
  const CommandResult back = Probecal("step-response '" + Path("back.csv") + "' --column P1");
  EXPECT_EQ(back.code, 2);
  EXPECT_NE(back.err.find(Path("back.csv") + ":8: time -0.5 is not after"), std::string::npos)
      << back.err;

  std::string flat = "time[s],p[Pa]\n";
  for (int k = 0; k < 200; ++k) {
    flat += std::to_string(k * 1e-3) + "," + std::to_string(0.1 * ((k * 37) % 11)) + "\n";
  }
  Write("flat.csv", flat);
  const CommandResult f = Probecal("step-response '" + Path("flat.csv") + "'");
  EXPECT_EQ(f.code, 2);
  EXPECT_NE(f.err.find("no detectable step"), std::string::npos) << f.err;

  Write("short.csv", Table("time[s],P1[Pa],P2[Pa]", 10));
  const CommandResult s = Probecal("step-response '" + Path("short.csv") + "' --column P1");
  EXPECT_EQ(s.code, 2);
  EXPECT_NE(s.err.find("too few samples: 10"), std::string::npos) << s.err;

  Write("header.csv", "time,p[Pa]\n0,1\n");
  const CommandResult h = Probecal("step-response '" + Path("header.csv") + "'");
  EXPECT_EQ(h.code, 2);
  EXPECT_NE(h.err.find(Path("header.csv") + ":1: time column 'time' needs the unit"),
            std::string::npos)
      << h.err;

  const CommandResult missing = Probecal("step-response '" + Path("missing.csv") + "'");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("missing.csv"), std::string::npos) << missing.err;
}

TEST_F(Cli, StepResponseUsageErrors) {
  EXPECT_EQ(Probecal("step-response").code, 2);
  EXPECT_EQ(Probecal("step-response '" + kFixture + "' --simulate 60,0.35").code, 2);
  EXPECT_EQ(Probecal("step-response '" + kFixture + "' --rate 1000").code, 2);
  EXPECT_EQ(Probecal("step-response --simulate 60").code, 2);
  EXPECT_EQ(Probecal("step-response --simulate 60,-1").code, 2);
  EXPECT_EQ(Probecal("step-response --simulate 60,0.35 --noise -1").code, 2);
  EXPECT_EQ(Probecal("step-response --simulate 60,0.35 --seed x").code, 2);
  EXPECT_EQ(Probecal("step-response a.csv b.csv").code, 2);
  const CommandResult help = Probecal("step-response --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("--simulate"), std::string::npos);
}

// A chain far faster than the sample rate (fn above the Nyquist frequency) cannot be fitted: the
// report is still printed, with warnings, and the command exits 1.
TEST_F(Cli, StepResponseUnresolvableChainExitsOne) {
  const CommandResult r = Probecal("step-response --simulate 20000,1 --rate 5000");
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("did not converge"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("warning:"), std::string::npos) << r.out;
}

}  // namespace
