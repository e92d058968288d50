// Issue #8 acceptance 4: `probecal report calibration` renders a PDF headless (offscreen Qt) from
// a library calibration made by the simulated rig, and one page as PNG; bad input names what is
// wrong, exits non-zero and leaves no file behind.
#include <gtest/gtest.h>

#include "cli_fixture.hpp"

namespace {

using probecal::cli_test::Cli;
namespace fs = std::filesystem;

const std::string kLabRig =
    std::string(PROBECAL_SOURCE_DIR) + "/resources/rigs/lab-vxm-dsa3217.json";

constexpr const char* kPlan = R"({
  "schema": "probecal.sweep-plan", "schema_version": 1, "name": "report test",
  "grid": {"pitch_deg": {"from": -12, "to": 12, "step": 3},
           "yaw_deg": {"from": -12, "to": 12, "step": 3}},
  "settle": {"mode": "fixed", "time_s": 0.2}, "dwell": {"mode": "fixed", "time_s": 0.5},
  "validation": {"pitch_deg": {"from": -10, "to": 10, "step": 5},
                 "yaw_deg": {"from": -10, "to": 10, "step": 5}},
  "tunnel": {"reading_s": 0.5}, "zero": {"before": true, "time_s": 1}
})";

int PdfPages(const std::string& bytes) {
  int pages = 0;
  for (std::size_t at = bytes.find("/Type /Page"); at != std::string::npos;
       at = bytes.find("/Type /Page", at + 1)) {
    if (bytes.compare(at, 12, "/Type /Pages") != 0) ++pages;
  }
  return pages;
}

TEST_F(Cli, ReportCalibrationWritesAPdfAndAPngPage) {
  const std::string db = " --db '" + Path("lab.db") + "'";
  Write("plan.json", kPlan);
  ASSERT_EQ(Probecal("probe add Kirk" + db).code, 0);
  auto sweep = Probecal("sweep --rig '" + kLabRig + "' --plan '" + Path("plan.json") +
                        "' --probe Kirk --simulated" + db);
  ASSERT_EQ(sweep.code, 0) << sweep.err;
  auto fit = Probecal("fit --probe Kirk --uncertainty-draws 0" + db);
  ASSERT_EQ(fit.code, 0) << fit.err;

  auto report = Probecal("report calibration --probe Kirk -o '" + Path("kirk.pdf") + "' --png '" +
                         Path("page1.png") + "'" + db);
  ASSERT_EQ(report.code, 0) << report.err;
  EXPECT_NE(report.out.find("2 pages (probe Kirk version 1)"), std::string::npos) << report.out;
  const std::string pdf = probecal::ReadFileBytes(Path("kirk.pdf")).value_or("");
  ASSERT_GT(pdf.size(), 20000u);
  EXPECT_EQ(pdf.substr(0, 5), "%PDF-");
  EXPECT_EQ(PdfPages(pdf), 2);
  const std::string png = probecal::ReadFileBytes(Path("page1.png")).value_or("");
  ASSERT_GT(png.size(), 20000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");

  // Unknown probe, unknown version, missing page: a clear error, exit 2, no file.
  auto nobody = Probecal("report calibration --probe Spock -o '" + Path("spock.pdf") + "'" + db);
  EXPECT_EQ(nobody.code, 2);
  EXPECT_NE(nobody.err.find("Spock"), std::string::npos) << nobody.err;
  EXPECT_FALSE(fs::exists(Path("spock.pdf")));
  auto version =
      Probecal("report calibration --probe Kirk --version 7 -o '" + Path("v7.pdf") + "'" + db);
  EXPECT_EQ(version.code, 2) << version.err;
  EXPECT_FALSE(fs::exists(Path("v7.pdf")));
  auto usage = Probecal("report calibration --probe Kirk" + db);
  EXPECT_EQ(usage.code, 2);
  EXPECT_NE(usage.err.find("--output"), std::string::npos) << usage.err;
  // An output folder that does not exist: named, nothing written.
  auto folder =
      Probecal("report calibration --probe Kirk -o '" + Path("no/such/dir/r.pdf") + "'" + db);
  EXPECT_NE(folder.code, 0);
  EXPECT_NE(folder.err.find("no/such/dir/r.pdf"), std::string::npos) << folder.err;
}

}  // namespace

namespace {

// `probecal report flight` on a synthetic orbit with the paper's biases injected.
TEST_F(Cli, ReportFlightWritesAPdf) {
  auto sim =
      Probecal("simulate-flight --scenario '" + std::string(PROBECAL_SOURCE_DIR) +
               "/resources/flights/orbit-laminar.json' --biases paper000 --duration 300 -o '" +
               Path("flight") + "'");
  ASSERT_EQ(sim.code, 0) << sim.err;
  auto report = Probecal("report flight --config '" + Path("flight/flight.json") + "' -o '" +
                         Path("flight.pdf") + "' --png '" + Path("flight.png") + "' --page 2");
  ASSERT_EQ(report.code, 0) << report.err;
  EXPECT_NE(report.out.find("pages (flight "), std::string::npos) << report.out;
  const std::string pdf = probecal::ReadFileBytes(Path("flight.pdf")).value_or("");
  EXPECT_EQ(pdf.substr(0, 5), "%PDF-");
  EXPECT_GE(PdfPages(pdf), 2);
  EXPECT_TRUE(fs::exists(Path("flight.png")));

  auto missing =
      Probecal("report flight --config '" + Path("nope.json") + "' -o '" + Path("nope.pdf") + "'");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("nope.json"), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(Path("nope.pdf")));
}

}  // namespace
