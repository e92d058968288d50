// Issue 5 as a user runs it: simulate-flight writes a flight in the real formats, flight process
// turns it into CF NetCDF whose header ncdump shows with the required names, units and
// standard names; log info and log export on the real DataFlash and ULog fixtures; bad input is
// an error naming the file, with nothing half-written.
#include <gtest/gtest.h>

#include <cmath>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_fixture.hpp"

namespace probecal::cli_test {
namespace {

const std::string kData = PROBECAL_TEST_DATA_DIR;

TEST_F(Cli, SimulatedFlightProcessesToNetcdfWithTheCfNames) {
  const std::string scenario =
      std::string(PROBECAL_SOURCE_DIR) + "/resources/flights/orbit-laminar.json";
  auto sim = Probecal("simulate-flight --scenario '" + scenario +
                      "' --biases none --duration 120 -o '" + Path("f") + "'");
  ASSERT_EQ(sim.code, 0) << sim.err;
  auto run = Probecal("flight process --config '" + Path("f/flight.json") + "' -o '" +
                      Path("wind.nc") + "' --csv '" + Path("wind x.csv") + "' --json");
  ASSERT_EQ(run.code, 0) << run.err;
  const auto report = nlohmann::json::parse(run.out);
  ASSERT_EQ(report["offsets"].size(), 3u);
  EXPECT_EQ(report["offsets"][1]["stream"], "probe_daq");
  EXPECT_GT(report["offsets"][1]["peak_correlation"].get<double>(), 0.9);
  EXPECT_GT(report["samples"].get<int>(), 20000);
  EXPECT_TRUE(report["timings_s"].contains("total"));
  ASSERT_TRUE(report.contains("truth"));
  EXPECT_LT(report["truth"]["upward"]["rmse"].get<double>(), 0.1);
  EXPECT_TRUE(fs::exists(Path("wind x.csv")));

  if (std::system("ncdump -h /dev/null >/dev/null 2>&1") == 127) GTEST_SKIP() << "no ncdump";
  const std::string header = Path("header.txt");
  ASSERT_EQ(std::system(("ncdump -h '" + Path("wind.nc") + "' > '" + header + "'").c_str()), 0);
  const std::string cdl = probecal::ReadFileBytes(header).value_or("");
  for (const char* needle :
       {"eastward_wind:standard_name = \"eastward_wind\"", "northward_wind:units = \"m s-1\"",
        "upward_air_velocity:standard_name = \"upward_air_velocity\"",
        "wind_direction:standard_name = \"wind_from_direction\"", "air_temperature:units = \"K\"",
        "air_pressure:units = \"Pa\"", "time:units = \"seconds since 1970-01-01",
        ":Conventions = \"CF-1.8, WMO-CF-1.0\"", ":featureType = \"trajectory\"",
        ":probe_name = ", ":calibration_version = ", ":software_version = \"probecal"}) {
    EXPECT_NE(cdl.find(needle), std::string::npos) << needle;
  }
  // Issue 20: `history` is the whole command line as run (program and command included), each
  // word quoted as a shell reads it back (ncdump writes a quote as \').
  const std::string history = ":history = \"probecal flight process --config " +
                              Path("f/flight.json") + " -o " + Path("wind.nc") + " --csv \\'" +
                              Path("wind x.csv") + "\\' --json\"";
  EXPECT_NE(cdl.find(history), std::string::npos) << history << "\n" << cdl.substr(0, 4000);
}

// Issue 6 as a user runs it: flight correct on a simulated orbit with paper 000's biases prints
// one JSON object with the biases, the objective before and after, the segment and the timing,
// writes the corrected wind, and is judged against the truth; a too short segment is an error.
TEST_F(Cli, FlightCorrectReportsTheBiasesAndWritesTheCorrectedWind) {
  const std::string scenario =
      std::string(PROBECAL_SOURCE_DIR) + "/resources/flights/orbit-laminar.json";
  auto sim = Probecal("simulate-flight --scenario '" + scenario +
                      "' --biases paper000 --duration 300 -o '" + Path("f") + "'");
  ASSERT_EQ(sim.code, 0) << sim.err;
  auto run = Probecal("flight correct --config '" + Path("f/flight.json") + "' --json -o '" +
                      Path("corrected.nc") + "'");
  ASSERT_EQ(run.code, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  for (const char* key :
       {"delta_theta_deg", "delta_phi_deg", "delta_gamma_deg", "zeta", "delta_t_s",
        "objective_before", "objective_after", "segment", "method", "iterations", "elapsed_s"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["method"], "staged");
  EXPECT_LT(j["objective_after"].get<double>(), j["objective_before"].get<double>());
  EXPECT_NEAR(j["delta_theta_deg"].get<double>(), -6.4, 0.3);
  EXPECT_NEAR(j["zeta"].get<double>(), 1.07, 0.01);
  ASSERT_TRUE(j.contains("truth"));
  EXPECT_LT(j["truth"]["rmse_east_mps"].get<double>(), 0.2);
  EXPECT_LT(j["truth"]["rmse_north_mps"].get<double>(), 0.2);
  EXPECT_TRUE(std::filesystem::exists(Path("corrected.nc")));
  // The evidence: the sonic comparison and profiles before and after, the Monte Carlo wind
  // uncertainty, and the series behind the figures.
  EXPECT_LT(std::abs(j["reference"]["after"]["speed_mps"]["mean_difference"].get<double>()),
            std::abs(j["reference"]["before"]["speed_mps"]["mean_difference"].get<double>()));
  EXPECT_EQ(j["profile"]["after"].size(), j["profile"]["before"].size());
  auto joint = Probecal("flight correct --config '" + Path("f/flight.json") +
                        "' --method joint --spread 0 --monte-carlo 10 --json --evidence '" +
                        Path("evidence") + "'");
  ASSERT_EQ(joint.code, 0) << joint.err;
  const auto jj = nlohmann::json::parse(joint.out);
  EXPECT_TRUE(jj.contains("sigma"));
  ASSERT_TRUE(jj.contains("wind_uncertainty"));
  EXPECT_GT(jj["wind_uncertainty"]["median_sigma_east_mps"].get<double>(), 0.03);
  EXPECT_LT(jj["wind_uncertainty"]["median_sigma_east_mps"].get<double>(), 0.3);
  for (const char* name : {"wind_before_after.csv", "spectrum.csv", "profile.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(Path("evidence/") + name)) << name;
  }
  EXPECT_NE(
      Probecal("flight correct --config '" + Path("f/flight.json") + "' --monte-carlo 3").code, 0);
  auto short_segment =
      Probecal("flight correct --config '" + Path("f/flight.json") + "' --segment 100:120");
  EXPECT_NE(short_segment.code, 0);
  EXPECT_NE(short_segment.err.find("shorter"), std::string::npos) << short_segment.err;
  auto bad = Probecal("flight correct --config '" + Path("f/flight.json") + "' --method simplex");
  EXPECT_NE(bad.code, 0);
}

TEST_F(Cli, FlightProcessNamesABrokenFileAndWritesNothing) {
  const std::string scenario =
      std::string(PROBECAL_SOURCE_DIR) + "/resources/flights/orbit-laminar.json";
  ASSERT_EQ(
      Probecal("simulate-flight --scenario '" + scenario + "' --duration 60 -o '" + Path("f") + "'")
          .code,
      0);
  Write("f/ins.vn300", "not a VectorNav capture");
  auto run = Probecal("flight process --config '" + Path("f/flight.json") + "' -o '" +
                      Path("wind.nc") + "'");
  EXPECT_EQ(run.code, 2) << run.err;
  EXPECT_NE(run.err.find("ins.vn300"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(Path("wind.nc")));
}

TEST_F(Cli, LogInfoAndExportOnRealDataflashAndUlog) {
  auto info = Probecal("log info '" + kData + "/flight/ardupilot/center_0003.bin' --json");
  ASSERT_EQ(info.code, 0) << info.err;
  const auto j = nlohmann::json::parse(info.out);
  EXPECT_EQ(j["format"], "dataflash");
  bool att = false;
  for (const auto& m : j["messages"]) att = att || m["name"] == "ATT";
  EXPECT_TRUE(att);
  auto ulog = Probecal("log info '" + kData + "/flight/px4/sample_log_small.ulg'");
  ASSERT_EQ(ulog.code, 0) << ulog.err;
  EXPECT_NE(ulog.out.find("vehicle_attitude"), std::string::npos);
  auto exp = Probecal("log export '" + kData +
                      "/flight/ardupilot/test_log_centre_position.BIN' --messages ATT,GPS -o '" +
                      Path("merged.csv") + "'");
  ASSERT_EQ(exp.code, 0) << exp.err;
  const std::string csv = probecal::ReadFileBytes(Path("merged.csv")).value_or("");
  EXPECT_NE(csv.find("ATT.Roll [deg]"), std::string::npos) << csv.substr(0, 300);
  auto bad = Probecal("log export '" + kData +
                      "/flight/ardupilot/center_0003.bin' --messages NOPE"
                      " -o '" +
                      Path("x.csv") + "'");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("NOPE"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(Path("x.csv")));
  Write("empty.bin", "");
  EXPECT_EQ(Probecal("log info '" + Path("empty.bin") + "'").code, 2);
}

// Issue 6: the per-aircraft record. Biases found on one flight (--store) are applied to another
// flight of the same aircraft (flight process --biases-from); an unknown aircraft is an error.
TEST_F(Cli, BiasesStoredFromOneFlightCorrectTheNext) {
  const std::string scenario =
      std::string(PROBECAL_SOURCE_DIR) + "/resources/flights/orbit-laminar.json";
  for (const char* seed : {"1", "2"}) {
    auto sim = Probecal("simulate-flight --scenario '" + scenario +
                        "' --biases paper000 --duration 240 --seed " + seed + " -o '" +
                        Path(std::string("f") + seed) + "'");
    ASSERT_EQ(sim.code, 0) << sim.err;
  }
  const std::string db = " --db '" + Path("library.db") + "'";
  auto correct = Probecal("flight correct --config '" + Path("f1/flight.json") +
                          "' --spread 0 --store --aircraft 'sUAS 2' --json" + db);
  ASSERT_EQ(correct.code, 0) << correct.err;
  EXPECT_EQ(nlohmann::json::parse(correct.out)["stored_record"]["id"], 1);
  auto plain = Probecal("flight process --config '" + Path("f2/flight.json") + "' -o '" +
                        Path("plain.nc") + "' --json" + db);
  ASSERT_EQ(plain.code, 0) << plain.err;
  auto applied = Probecal("flight process --config '" + Path("f2/flight.json") + "' -o '" +
                          Path("applied.nc") + "' --biases-from 'sUAS 2' --json" + db);
  ASSERT_EQ(applied.code, 0) << applied.err;
  const auto p = nlohmann::json::parse(plain.out);
  const auto a = nlohmann::json::parse(applied.out);
  EXPECT_EQ(a["bias_record"]["id"], 1);
  const double before = p["truth"]["northward"]["rmse"].get<double>();
  const double after = a["truth"]["northward"]["rmse"].get<double>();
  EXPECT_GT(before, 0.5);
  EXPECT_LT(after, 0.2);
  auto missing = Probecal("flight process --config '" + Path("f2/flight.json") + "' -o '" +
                          Path("x.nc") + "' --biases-from 'sUAS 9'" + db);
  EXPECT_NE(missing.code, 0);
  EXPECT_NE(missing.err.find("no bias record for aircraft 'sUAS 9'"), std::string::npos)
      << missing.err;
  EXPECT_FALSE(std::filesystem::exists(Path("x.nc")));
}

// Issue 7 acceptance 4 as a user runs it: flight profile on a stepped turbulent flight writes a
// CF profile file that ncdump reads, with the names, units and standard names checked; the
// levels, the trend over visits and the ground reference's intervals in --json; a bad --levels
// is an error and writes nothing.
TEST_F(Cli, FlightProfileWritesACfProfileFile) {
  const std::string scenario =
      std::string(PROBECAL_SOURCE_DIR) + "/resources/flights/stepped-turbulent.json";
  ASSERT_EQ(Probecal("simulate-flight --scenario '" + scenario + "' -o '" + Path("f") + "'").code,
            0);
  auto run = Probecal("flight profile --config '" + Path("f/flight.json") + "' -o '" +
                      Path("profile.nc") + "' --csv '" + Path("profile.csv") + "' --spectra '" +
                      Path("spectra.csv") + "' --correct --json");
  ASSERT_EQ(run.code, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  ASSERT_EQ(j["levels"].size(), 3U);  // 20 m, 120 m, 20 m again
  EXPECT_EQ(j["levels"][2]["visit"], 2);
  EXPECT_LT(j["levels"][0]["reynolds_stress_m2_s2"]["u1u3"].get<double>(), 0.0);
  EXPECT_EQ(j["trend"].size(), 2U);
  EXPECT_GE(j["reference"].size(), 1U);
  EXPECT_EQ(j["corrections"].size(), 1U);
  EXPECT_TRUE(fs::exists(Path("profile.csv")));
  const std::string spectra = probecal::ReadFileBytes(Path("spectra.csv")).value_or("");
  EXPECT_EQ(spectra.rfind("level,component,frequency_hz,psd_m2_s-2_Hz-1,reference_minus", 0), 0U);
  EXPECT_NE(spectra.find("\n2,u3,"), std::string::npos);  // every level and component

  auto bad = Probecal("flight profile --config '" + Path("f/flight.json") + "' -o '" +
                      Path("bad.nc") + "' --levels 100:x");
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.err.find("--levels"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(Path("bad.nc")));

  if (std::system("ncdump -h /dev/null >/dev/null 2>&1") == 127) GTEST_SKIP() << "no ncdump";
  const std::string header = Path("profile.txt");
  ASSERT_EQ(std::system(("ncdump -h '" + Path("profile.nc") + "' > '" + header + "'").c_str()), 0);
  const std::string cdl = probecal::ReadFileBytes(header).value_or("");
  for (const char* needle :
       {":featureType = \"profile\"", ":Conventions = \"CF-1.8\"", "level = 3",
        "altitude:standard_name = \"altitude\"", "altitude:positive = \"up\"",
        "time:units = \"seconds since 1970-01-01", "time:bounds = \"time_bounds\"",
        "wind_speed:standard_name = \"wind_speed\"", "wind_speed:units = \"m s-1\"",
        "wind_from_direction:units = \"degree\"", "tke:units = \"m2 s-2\"",
        "u1u3:units = \"m2 s-2\"", "virtual_potential_temperature:units = \"K\"",
        "humidity_mixing_ratio:standard_name = \"humidity_mixing_ratio\"",
        "level_kind:flag_meanings = \"loiter ascent descent\"", "trend_altitude",
        ":corrections_applied = \"", ":comment = \"humidity from the PTU sonde"}) {
    EXPECT_NE(cdl.find(needle), std::string::npos) << needle;
  }
}

}  // namespace
}  // namespace probecal::cli_test
