// Issue 6: the per-aircraft bias-correction record (migration 002): stored with its
// uncertainties, listed per aircraft, the latest found for the next flight, bad records refused,
// and a version-1 library migrated with its data kept.
#include <gtest/gtest.h>

#include <cmath>

#include "store_test_support.hpp"

namespace probecal::calibration::store_test {
namespace {

AircraftBiasRecord Record(const std::string& aircraft, double dtheta) {
  AircraftBiasRecord r;
  r.aircraft = aircraft;
  r.flight_id = "flight-" + std::to_string(dtheta);
  r.method = "staged";
  r.objective = "Eq. 14 (conditioned means)";
  r.segment_t0_s = 5.0;
  r.segment_t1_s = 615.0;
  r.delta_theta_deg = dtheta;
  r.delta_phi_deg = 0.78;
  r.delta_gamma_deg = 1.3;
  r.zeta = 1.15;
  r.delta_t_s = 2.6;
  r.uncertainty = {0.13, 1.5, 0.22, 0.009, AircraftBiasRecord::kUnknown};
  r.probe_name = "Kirk";
  r.calibration_version = "3";
  return r;
}

TEST(AircraftBiases, StoredListedAndTheLatestFound) {
  TempDir dir;
  ProbeStore store = OpenStore(dir.path() / "library.db");
  auto a = store.AddAircraftBias(Record("sUAS 2", -3.9));
  ASSERT_TRUE(a) << a.error().ToString();
  EXPECT_GT(a->id, 0);
  EXPECT_FALSE(a->created_utc.empty());
  ASSERT_TRUE(store.AddAircraftBias(Record("sUAS 1", -6.4)));
  auto b = store.AddAircraftBias(Record("sUAS 2", -3.8));
  ASSERT_TRUE(b);

  auto list = store.ListAircraftBiases("sUAS 2");
  ASSERT_TRUE(list) << list.error().ToString();
  ASSERT_EQ(list->size(), 2U);
  EXPECT_EQ((*list)[0].delta_theta_deg, -3.9);
  EXPECT_EQ((*list)[1].delta_theta_deg, -3.8);
  auto latest = store.FindAircraftBias("sUAS 2");
  ASSERT_TRUE(latest);
  EXPECT_EQ(latest->id, b->id);
  EXPECT_EQ(latest->zeta, 1.15);
  EXPECT_EQ(latest->delta_t_s, 2.6);
  EXPECT_EQ(latest->uncertainty[2], 0.22);
  EXPECT_TRUE(std::isnan(latest->uncertainty[4]));  // unknown stays unknown (NULL)
  EXPECT_EQ(latest->probe_name, "Kirk");
  EXPECT_EQ(latest->objective, "Eq. 14 (conditioned means)");
  auto first = store.FindAircraftBias("sUAS 2", a->id);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->delta_theta_deg, -3.9);

  auto none = store.FindAircraftBias("sUAS 9");
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find("no bias record for aircraft 'sUAS 9'"), std::string::npos)
      << none.error().message;
  EXPECT_FALSE(store.FindAircraftBias("sUAS 1", b->id));  // an id of another aircraft
}

TEST(AircraftBiases, BadRecordsAreRefused) {
  TempDir dir;
  ProbeStore store = OpenStore(dir.path() / "library.db");
  auto r = Record("", -3.9);
  EXPECT_FALSE(store.AddAircraftBias(r));
  r = Record("sUAS 2", -3.9);
  r.zeta = 0.0;
  EXPECT_FALSE(store.AddAircraftBias(r));
  r = Record("sUAS 2", -3.9);
  r.segment_t1_s = r.segment_t0_s;
  EXPECT_FALSE(store.AddAircraftBias(r));
  r = Record("sUAS 2", std::nan(""));
  EXPECT_FALSE(store.AddAircraftBias(r));
  auto list = store.ListAircraftBiases("sUAS 2");
  ASSERT_TRUE(list);
  EXPECT_TRUE(list->empty());
}

TEST(AircraftBiases, AVersionOneLibraryIsMigratedWithItsProbes) {
  TempDir dir;
  const auto path = dir.path() / "library.db";
  {
    ProbeStore store = OpenStore(path);
    ProbeRecord kirk;
    kirk.name = "Kirk";
    ASSERT_TRUE(store.AddProbe(kirk));
  }
  {  // back to what a version-1 probecal wrote
    RawDb raw(path);
    ASSERT_TRUE(raw.Exec("DROP TABLE aircraft_biases; PRAGMA user_version = 1"));
  }
  ProbeStore store = OpenStore(path);
  EXPECT_EQ(store.schema_version(), 2);
  EXPECT_TRUE(store.FindProbe("Kirk"));
  EXPECT_TRUE(store.AddAircraftBias(Record("sUAS 2", -3.9)));
}

}  // namespace
}  // namespace probecal::calibration::store_test
