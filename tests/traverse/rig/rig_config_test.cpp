// Rig configuration files: the bundled example reads, writing what was read reads back the same,
// and every kind of mistake is refused with the file and the JSON path named.
#include "probecal/traverse/rig_config.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "probecal/core/file_io.hpp"

namespace probecal::traverse {
namespace {

const std::string kExample =
    std::string(PROBECAL_SOURCE_DIR) + "/resources/rigs/lab-vxm-dsa3217.json";

TEST(RigConfig, BundledExampleReadsAndRoundTrips) {
  auto c = ReadRigConfig(kExample);
  ASSERT_TRUE(c) << c.error().ToString();
  EXPECT_EQ(c->traverse.controller, ControllerKind::kVxm);
  EXPECT_EQ(c->traverse.port, "serial:/dev/ttyUSB0");
  EXPECT_EQ(c->traverse.axes.yaw.motor, 2);
  EXPECT_DOUBLE_EQ(c->traverse.axes.pitch.backlash_deg, 0.5);
  EXPECT_EQ(c->scanner.driver, ScannerKind::kDsa3217);
  EXPECT_EQ(*c->scanner.channels.channel[static_cast<int>(ChannelRole::kTotal)], 5);
  EXPECT_DOUBLE_EQ(c->ambient.pressure_pa, 97500.0);
  auto again = ParseRigConfig(WriteRigConfig(*c), "again.json");
  ASSERT_TRUE(again) << again.error().ToString();
  EXPECT_EQ(WriteRigConfig(*again), WriteRigConfig(*c));
}

void ExpectError(const nlohmann::json& doc, const std::string& fragment) {
  auto c = ParseRigConfig(doc.dump(), "rig.json");
  ASSERT_FALSE(c) << doc.dump();
  EXPECT_EQ(c.error().file, "rig.json");
  EXPECT_NE(c.error().ToString().find(fragment), std::string::npos) << c.error().ToString();
}

TEST(RigConfig, MistakesNameTheField) {
  const auto good = nlohmann::json::parse(ReadFileBytes(kExample).value());
  auto j = good;
  j["traverse"]["axes"]["pitch"]["steps_per_degree"] = -1;
  ExpectError(j, "traverse.axes.pitch: axis pitch: steps_per_degree must lie in (0, 1e6]");
  j = good;
  j["traverse"]["axes"]["pitch"]["speed"] = 5;  // a typo must not pass silently
  ExpectError(j, "traverse.axes.pitch.speed: unknown member");
  j = good;
  j["traverse"]["axes"]["yaw"].erase("motor");
  ExpectError(j, "traverse.axes.yaw: missing member 'motor'");
  j = good;
  j["traverse"]["controller"] = "stepper9000";
  ExpectError(j, "traverse.controller");
  j = good;
  j["scanner"]["channels"]["P6"] = 9;
  ExpectError(j, "scanner.channels.P6: unknown channel role");
  j = good;
  j["scanner"]["channels"].erase("P3");
  ExpectError(j, "no channel for P3");
  j = good;
  j["scanner"]["channels"]["P2"] = 0;
  ExpectError(j, "two roles share one channel");
  j = good;
  j["traverse"]["baud"] = 1234;
  ExpectError(j, "traverse");
  j = good;
  j["traverse"]["kinematics"]["order"] = "roll-outer";
  ExpectError(j, "traverse.kinematics.order");
  j = good;
  j["schema_version"] = 2;
  ExpectError(j, "schema_version");
  auto bad = ParseRigConfig("{\"schema\": ", "broken.json");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().ToString().find("broken.json: byte"), std::string::npos);
}

}  // namespace
}  // namespace probecal::traverse
