// WriteSyntheticFlight: the flight folder in the real formats reads back through the readers of
// the DataFlash and instruments areas (compiled when their writers are in the tree).
#include <gtest/gtest.h>

#include <filesystem>

#include "probecal/core/sim/flight_files.hpp"
#include "probecal/core/sim/synthetic_flight.hpp"
#include "probecal/core/sim/truth_csv.hpp"
#include "sim_test_helpers.hpp"

#include "probecal/core/dataflash/autopilot.hpp"
#include "probecal/core/dataflash/reader.hpp"
#include "probecal/core/file_io.hpp"
#include "probecal/core/instruments/imet_xq.hpp"
#include "probecal/core/instruments/probe_daq.hpp"
#include "probecal/core/instruments/sonic.hpp"
#include "probecal/core/instruments/vn300.hpp"

namespace probecal::sim {
namespace {

TEST(SimFiles, FlightFolderReadsBackThroughTheReaders) {
  FlightSimulationOptions o = testing::QuietOrbit(20.0);
  o.wind.turbulence.enabled = true;
  o.biases = BiasOptions::Paper000();
  auto f = SimulateFlight(o);
  ASSERT_TRUE(f) << f.error().ToString();
  const auto dir = std::filesystem::temp_directory_path() / "probecal_sim_files_test";
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(WriteSyntheticFlight(*f, dir));
  auto read = [&](const char* name) {
    auto b = ReadFileBytes(dir / name);
    EXPECT_TRUE(b) << name;
    return b ? *b : std::string();
  };
  auto truth = ReadTruthCsv(read("truth.csv"));
  ASSERT_TRUE(truth) << truth.error().ToString();
  EXPECT_EQ(truth->truth.wind_east, f->truth.wind_east);
  auto daq = instruments::ReadProbeDaqCsv(read("probe_daq.csv"));
  ASSERT_TRUE(daq) << daq.error().ToString();
  ASSERT_EQ(daq->size(), f->probe_daq.size());
  EXPECT_NEAR(daq->centre[777], f->probe_daq.centre[777], 1e-3);
  EXPECT_NEAR(daq->time_s[777], f->probe_daq.time_s[777], 1e-6);
  auto ins = instruments::ReadVn300Stream(read("ins.vn300"));
  ASSERT_TRUE(ins) << ins.error().ToString();
  ASSERT_EQ(ins->ins.size(), f->ins.size());
  EXPECT_NEAR(ins->ins.pitch_deg[100], f->ins.pitch_deg[100], 1e-4);
  EXPECT_NEAR(ins->ins.lat_deg[100], f->ins.lat_deg[100], 1e-9);
  auto log = dataflash::ReadDataFlash(read("autopilot.bin"));
  ASSERT_TRUE(log) << log.error().ToString();
  auto ap = dataflash::ExtractAutopilot(*log);
  ASSERT_TRUE(ap) << ap.error().ToString();
  EXPECT_EQ(ap->gps.time_s.size(), f->autopilot.gps.time_s.size());
  EXPECT_EQ(ap->airspeed.time_s.size(), f->autopilot.airspeed.time_s.size());
  auto ptu = instruments::ReadImetXq(read("imet.txt"));
  ASSERT_TRUE(ptu) << ptu.error().ToString();
  ASSERT_EQ(ptu->size(), f->ptu.size());
  EXPECT_EQ(ptu->time_unix_s[3], f->ptu.time_unix_s[3]);
  EXPECT_NEAR(ptu->temperature_k[3], f->ptu.temperature_k[3], 0.006);
  auto sonic = instruments::ReadSonicCsv(read("sonic.csv"));
  ASSERT_TRUE(sonic) << sonic.error().ToString();
  ASSERT_EQ(sonic->size(), f->sonic.size());
  EXPECT_NEAR(sonic->u[50], f->sonic.u[50], 1e-3);
  EXPECT_NEAR(sonic->time_unix_s[50], f->sonic.time_unix_s[50], 1e-6);
  const auto config = nlohmann::json::parse(read("flight.json"));
  EXPECT_EQ(config["schema"], "probecal.flight");
  EXPECT_EQ(config["streams"]["ptu"]["file"], "imet.txt");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace probecal::sim
