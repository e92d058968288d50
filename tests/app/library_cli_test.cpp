// The probe library from the command line (issue #4): two calibration versions of "Kirk" and one
// of "Spock" coexist and `compare` reports their difference (acceptance 4); export -> import ->
// apply round trips in JSON, CSV and .mat give identical outputs (acceptance 3); bad input names
// the file and gives exit code 2.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_fixture.hpp"

namespace {

using probecal::cli_test::Cli;
using probecal::cli_test::CommandResult;

const std::string kData =
    std::string(PROBECAL_TEST_DATA_DIR) + "/calibration/aeroprobe-nasa-16328/";

TEST_F(Cli, LibraryVersionsCompareExportImportApply) {
  const std::string db = " --db '" + Path("lib.db") + "'";
  ASSERT_EQ(Probecal("probe add Kirk --serial 16328-11" + db).code, 0);
  EXPECT_EQ(Probecal("probe add Kirk" + db).code, 2) << "a second Kirk";
  const CommandResult imp = Probecal("import pcf '" + kData + "16328-11/16328-11_M100.csv' '" +
                                     kData + "16328-11/16328-11_M200.csv' --probe Kirk" + db);
  ASSERT_EQ(imp.code, 0) << imp.err;
  ASSERT_EQ(
      Probecal("import pcf '" + kData + "16328-12/16328-12_M100.csv' --probe Spock" + db).code, 0);
  // Kirk v1 from both speeds (poly), v2 from the same sweeps with the local method; Spock v1.
  const CommandResult v1 = Probecal("fit --probe Kirk --method poly" + db);
  ASSERT_EQ(v1.code, 0) << v1.err;
  EXPECT_NE(v1.out.find("stored as Kirk version 1"), std::string::npos) << v1.out;
  ASSERT_EQ(Probecal("fit --probe Kirk --method local" + db).code, 0);
  ASSERT_EQ(Probecal("fit --probe Spock" + db).code, 0);
  const CommandResult list = Probecal("calibrations --probe Kirk --json" + db);
  ASSERT_EQ(list.code, 0) << list.err;
  const auto versions = nlohmann::json::parse(list.out);
  ASSERT_EQ(versions.size(), 2U);
  EXPECT_EQ(versions[1]["version"], 2);
  EXPECT_EQ(versions[1]["method"], "local");
  EXPECT_EQ(nlohmann::json::parse(Probecal("calibrations --probe Spock --json" + db).out).size(),
            1U);

  const CommandResult cmp = Probecal("compare --probe Kirk 1 2 --json" + db);
  ASSERT_EQ(cmp.code, 0) << cmp.err;
  const auto c = nlohmann::json::parse(cmp.out);
  EXPECT_GT(c["alpha_deg"]["rmse"].get<double>(), 0.0);
  EXPECT_LT(c["alpha_deg"]["max_abs"].get<double>(), 1.0);
  const auto self = nlohmann::json::parse(Probecal("compare --probe Kirk 1 1 --json" + db).out);
  EXPECT_EQ(self["alpha_deg"]["max_abs"].get<double>(), 0.0);
  const auto spock =
      nlohmann::json::parse(Probecal("compare --probe Kirk 1 1 --probe-b Spock --json" + db).out);
  EXPECT_GT(spock["alpha_deg"]["max_abs"].get<double>(), c["alpha_deg"]["max_abs"].get<double>());

  // Export v1 in each format, import each back as a new version, export that as JSON, and apply
  // both to the same pressures: identical outputs.
  ASSERT_EQ(Probecal("pcf-export --pcf '" + kData + "16328-11/16328-11_M150.csv' -o '" +
                     Path("points.csv") + "'")
                .code,
            0);
  ASSERT_EQ(Probecal("export --probe Kirk --version 1 -o '" + Path("v1.json") + "'" + db).code, 0);
  ASSERT_EQ(Probecal("apply --calibration '" + Path("v1.json") + "' --input '" +
                     Path("points.csv") + "' -o '" + Path("flow-v1.csv") + "'")
                .code,
            0);
  const std::string reference = probecal::ReadFileBytes(Path("flow-v1.csv")).value();
  int version = 2;
  for (const char* format : {"json", "csv", "mat"}) {
    const std::string file = Path(std::string("kirk.") + format);
    const CommandResult e = Probecal("export --probe Kirk --version 1 --format " +
                                     std::string(format) + " -o '" + file + "'" + db);
    ASSERT_EQ(e.code, 0) << e.err;
    const CommandResult i = Probecal("import calibration '" + file + "' --probe Kirk" + db);
    ASSERT_EQ(i.code, 0) << i.err;
    ++version;
    EXPECT_NE(i.out.find("version " + std::to_string(version)), std::string::npos) << i.out;
    const std::string back = Path(std::string("back-") + format + ".json");
    ASSERT_EQ(Probecal("export --probe Kirk --version " + std::to_string(version) + " -o '" + back +
                       "'" + db)
                  .code,
              0);
    const std::string out = Path(std::string("flow-") + format + ".csv");
    ASSERT_EQ(Probecal("apply --calibration '" + back + "' --input '" + Path("points.csv") +
                       "' -o '" + out + "'")
                  .code,
              0);
    EXPECT_EQ(probecal::ReadFileBytes(out).value(), reference) << format;
    // The uncertainty map of the fit travels with the calibration.
    const auto doc = nlohmann::json::parse(probecal::ReadFileBytes(back).value());
    EXPECT_EQ(doc.at("uncertainty").at("points").size(), 95U + 95U) << format;
  }
}

// Issue 20: the nominal Mach of imported files survives import -> fit -> export (the stored
// document the calibration report renders), so two imported speeds stay two speeds (they were
// merged into one of "Mach 0.157", q off by 0.9 %); `fit --json` names the probe by its name,
// with its serial; the table names each speed's sweep and file without a stray parenthesis.
TEST_F(Cli, Issue20NominalMachSurvivesImportFitExport) {
  const std::string db = " --db '" + Path("lib.db") + "'";
  ASSERT_EQ(Probecal("probe add Kirk --serial 16328-3" + db).code, 0);
  ASSERT_EQ(Probecal("import pcf '" + kData + "16328-3/16328-3_M100.csv' '" + kData +
                     "16328-3/16328-3_M200.csv' --probe Kirk" + db)
                .code,
            0);
  const CommandResult table = Probecal("fit --probe Kirk" + db);
  ASSERT_EQ(table.code, 0) << table.err;
  EXPECT_NE(table.out.find("probe Kirk (serial 16328-3)"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("sweep 1 (16328-3_M100.csv) "), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("sweep 2 (16328-3_M200.csv) "), std::string::npos) << table.out;
  EXPECT_EQ(table.out.find(".csv)  "), table.out.find(".csv) ")) << table.out;
  const CommandResult fit = Probecal("fit --probe Kirk --json" + db);
  ASSERT_EQ(fit.code, 0) << fit.err;
  const auto summary = nlohmann::json::parse(fit.out);
  EXPECT_EQ(summary["probe"], "Kirk");
  EXPECT_EQ(summary["serial"], "16328-3");
  ASSERT_EQ(summary["speeds"].size(), 2U);
  EXPECT_DOUBLE_EQ(summary["speeds"][0]["mach_nominal"].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(summary["speeds"][1]["mach_nominal"].get<double>(), 0.2);
  EXPECT_LT(summary["validation"]["q_rel"]["rmse"].get<double>(), 0.003);
  ASSERT_EQ(Probecal("export --probe Kirk --version 2 -o '" + Path("kirk.json") + "'" + db).code,
            0);
  const auto doc = nlohmann::json::parse(probecal::ReadFileBytes(Path("kirk.json")).value());
  ASSERT_EQ(doc["speeds"].size(), 2U);
  EXPECT_DOUBLE_EQ(doc["speeds"][0]["conditions"]["mach_nominal"].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(doc["speeds"][1]["conditions"]["mach_nominal"].get<double>(), 0.2);
  EXPECT_NEAR(doc["speeds"][0]["conditions"]["mach"].get<double>(), 0.099, 0.002);
  EXPECT_NEAR(doc["speeds"][1]["conditions"]["mach"].get<double>(), 0.198, 0.002);
}

// The frequency response of a probe's pressure chain is stored with the probe.
TEST_F(Cli, StepResponseIsStoredWithTheProbe) {
  const std::string db = " --db '" + Path("lib.db") + "'";
  ASSERT_EQ(Probecal("probe add Kirk" + db).code, 0);
  const CommandResult r = Probecal("step-response --simulate 60,0.35 --seed 3 --probe Kirk" + db);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto show = nlohmann::json::parse(Probecal("probe show Kirk --json" + db).out);
  ASSERT_TRUE(show.contains("frequency_response"));
  EXPECT_NEAR(show["frequency_response"]["natural_frequency_hz"].get<double>(), 60.0, 1.2);
  EXPECT_NEAR(show["frequency_response"]["damping_ratio"].get<double>(), 0.35, 0.007);
  EXPECT_EQ(Probecal("step-response --simulate 60,0.35 --probe Nobody" + db).code, 2);
}

TEST_F(Cli, LibraryBadInput) {
  const std::string db = " --db '" + Path("lib.db") + "'";
  ASSERT_EQ(Probecal("probe add Kirk" + db).code, 0);
  const CommandResult none = Probecal("export --probe Kirk -o '" + Path("x.json") + "'" + db);
  EXPECT_EQ(none.code, 2);
  EXPECT_FALSE(std::filesystem::exists(Path("x.json")));
  EXPECT_EQ(Probecal("export --probe Nobody -o '" + Path("x.json") + "'" + db).code, 2);
  Write("bad.csv", "not a calibration\n");
  const CommandResult bad =
      Probecal("import calibration '" + Path("bad.csv") + "' --probe Kirk" + db);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("bad.csv:1"), std::string::npos) << bad.err;
  Write("text.db", "this is not sqlite");
  const CommandResult notdb = Probecal("probe list --db '" + Path("text.db") + "'");
  EXPECT_NE(notdb.code, 0);
  EXPECT_NE(notdb.err.find("text.db"), std::string::npos) << notdb.err;
  const CommandResult resume = Probecal("sweep --resume 99" + db);
  EXPECT_EQ(resume.code, 2);
  EXPECT_NE(resume.err.find("99"), std::string::npos) << resume.err;
}

}  // namespace
