// WriteWindCsv / ReadWindCsv: the layout (provenance block, header row with units), the
// precision of each column, the round trip, and errors that name the line and the column.
#include "probecal/core/output/wind_csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "probecal/core/delimited_text.hpp"
#include "wind_test_series.hpp"

namespace probecal::output {
namespace {

using testing::SyntheticProvenance;
using testing::SyntheticWindSeries;

constexpr const char* kHeaderRow =
    "time_unix_s,lat_deg,lon_deg,altitude_m,eastward_wind_mps,northward_wind_mps,"
    "upward_air_velocity_mps,wind_speed_mps,wind_from_direction_deg,air_temperature_k,"
    "relative_humidity_pct,air_pressure_pa,platform_roll_deg,platform_pitch_deg,"
    "platform_yaw_deg,airspeed_mps,angle_of_attack_deg,sideslip_angle_deg,quality_flags";

flight::WindSeries OneRow() {
  flight::WindSeries s;
  s.time_unix_s = {1679885884.380172413};
  s.lat_deg = {46.81224456};
  s.lon_deg = {6.94400712345};
  s.altitude_m = {494.2622845717234};
  s.eastward = {-1.23456789};
  s.northward = {0.0004999};
  s.upward = {std::nan("")};
  s.speed = {1.2345679};
  s.from_direction_deg = {90.00049};
  s.air_temperature_k = {278.3210547};
  s.relative_humidity_pct = {91.29356918718712};
  s.air_pressure_pa = {95612.66834365323};
  s.roll_deg = {-25.123456};
  s.pitch_deg = {3.0};
  s.yaw_deg = {359.99994};
  s.airspeed_mps = {18.0};
  s.alpha_deg = {4.00004};
  s.beta_deg = {-0.5};
  s.flags = {6};
  return s;
}

TEST(WindCsv, LayoutAndPrecision) {
  const std::string csv = WriteWindCsv(OneRow(), SyntheticProvenance());
  const auto lines = text::SplitLines(csv);
  ASSERT_EQ(lines.size(), 11U);
  EXPECT_EQ(lines[0].text, "# probecal wind series (docs/wind-file.md)");
  EXPECT_EQ(lines[1].text, "# probe_name: Kirk");
  EXPECT_EQ(lines[4].text, "# corrections_applied: time alignment, bias correction");
  EXPECT_EQ(lines[8].text, "# history: probecal flight --config flight.json -o out.nc");
  EXPECT_EQ(lines[9].text, kHeaderRow);
  // Time to 1 us, positions to 1e-7 deg, winds to 1 mm/s, T to 1 mK, p to 0.01 Pa.
  EXPECT_EQ(lines[10].text,
            "1679885884.380172,46.8122446,6.9440071,494.262,-1.235,0.000,nan,1.235,90.000,"
            "278.321,91.294,95612.67,-25.1235,3.0000,359.9999,18.000,4.0000,-0.5000,6");
}

TEST(WindCsv, RoundTripWithinThePrintedPrecision) {
  const flight::WindSeries s = SyntheticWindSeries(500, 9);
  const flight::WindProvenance p = SyntheticProvenance();
  flight::WindProvenance q;
  const auto back = ReadWindCsv(WriteWindCsv(s, p), &q);
  ASSERT_TRUE(back) << back.error().ToString();
  ASSERT_EQ(back->size(), s.size());
  auto near = [](const std::vector<double>& a, const std::vector<double>& b, double tol) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(std::isnan(a[i]), std::isnan(b[i])) << i;
      if (!std::isnan(a[i])) {
        ASSERT_NEAR(a[i], b[i], tol) << i;
      }
    }
  };
  near(back->time_unix_s, s.time_unix_s, 0.5e-6 + 1e-9);
  near(back->lat_deg, s.lat_deg, 0.5e-7 + 1e-12);
  near(back->lon_deg, s.lon_deg, 0.5e-7 + 1e-12);
  near(back->altitude_m, s.altitude_m, 0.5e-3 + 1e-12);
  near(back->eastward, s.eastward, 0.5e-3 + 1e-12);
  near(back->northward, s.northward, 0.5e-3 + 1e-12);
  near(back->upward, s.upward, 0.5e-3 + 1e-12);
  near(back->speed, s.speed, 0.5e-3 + 1e-12);
  near(back->from_direction_deg, s.from_direction_deg, 0.5e-3 + 1e-12);
  near(back->air_temperature_k, s.air_temperature_k, 0.5e-3 + 1e-12);
  near(back->relative_humidity_pct, s.relative_humidity_pct, 0.5e-3 + 1e-12);
  near(back->air_pressure_pa, s.air_pressure_pa, 0.5e-2 + 1e-10);
  near(back->roll_deg, s.roll_deg, 0.5e-4 + 1e-12);
  near(back->pitch_deg, s.pitch_deg, 0.5e-4 + 1e-12);
  near(back->yaw_deg, s.yaw_deg, 0.5e-4 + 1e-12);
  near(back->airspeed_mps, s.airspeed_mps, 0.5e-3 + 1e-12);
  near(back->alpha_deg, s.alpha_deg, 0.5e-4 + 1e-12);
  near(back->beta_deg, s.beta_deg, 0.5e-4 + 1e-12);
  EXPECT_EQ(back->flags, s.flags);
  EXPECT_EQ(q.probe_name, p.probe_name);
  EXPECT_EQ(q.calibration_version, p.calibration_version);
  EXPECT_EQ(q.calibration_source, p.calibration_source);
  EXPECT_EQ(q.corrections_applied, p.corrections_applied);
  EXPECT_EQ(q.software_version, p.software_version);
  EXPECT_EQ(q.flight_id, p.flight_id);
  EXPECT_EQ(q.platform_name, p.platform_name);
  EXPECT_EQ(q.history, p.history);
}

TEST(WindCsv, EmptyColumnsAndLineBreaksInProvenance) {
  flight::WindSeries s = OneRow();
  s.roll_deg.clear();
  s.flags.clear();
  flight::WindProvenance p;
  p.history = "probecal flight\n--config x.json";
  const std::string csv = WriteWindCsv(s, p);
  EXPECT_NE(csv.find("# history: probecal flight --config x.json\n"), std::string::npos);
  flight::WindProvenance q;
  const auto back = ReadWindCsv(csv, &q);
  ASSERT_TRUE(back) << back.error().ToString();
  EXPECT_TRUE(std::isnan(back->roll_deg[0]));
  EXPECT_EQ(back->flags[0], 0U);
  EXPECT_EQ(q.history, "probecal flight --config x.json");
}

TEST(WindCsv, ColumnsInAnyOrderCrlfAndExtraColumns) {
  const std::string header = std::string("extra,") + kHeaderRow;
  const std::string row =
      "zz,1679885884.5,46.8,6.9,494.2,1,2,3,2.236,206.565,278.3,50,95612.67,0,0,90,18,4,0.5,9";
  const auto back = ReadWindCsv("# probe_name: Spock\r\n" + header + "\r\n" + row + "\r\n");
  ASSERT_TRUE(back) << back.error().ToString();
  ASSERT_EQ(back->size(), 1U);
  EXPECT_EQ(back->time_unix_s[0], 1679885884.5);
  EXPECT_EQ(back->eastward[0], 1.0);
  EXPECT_EQ(back->from_direction_deg[0], 206.565);
  EXPECT_EQ(back->flags[0], 9U);
}

TEST(WindCsv, ErrorsNameTheLineAndColumn) {
  const std::string head = std::string("# probe_name: Kirk\n") + kHeaderRow + "\n";
  const std::string good =
      "1679885884.5,46.8,6.9,494.2,1,2,3,2.236,206.565,278.3,50,95612.67,0,0,90,18,4,0.5,0\n";

  auto r = ReadWindCsv("");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("no header"), std::string::npos);

  r = ReadWindCsv("# only comments\ntime_unix_s,lat_deg\n");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().line, 2);
  EXPECT_NE(r.error().message.find("lon_deg"), std::string::npos) << r.error().message;

  r = ReadWindCsv(head + good + "1679885884.6,46.8,6.9,494.2,1,2,3\n");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().line, 4);
  EXPECT_NE(r.error().message.find("7 fields"), std::string::npos) << r.error().message;

  std::string bad = good;
  bad.replace(bad.find("278.3"), 5, "warm!");
  r = ReadWindCsv(head + good + bad);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().line, 4);
  EXPECT_NE(r.error().message.find("air_temperature_k"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("warm!"), std::string::npos);
  EXPECT_NE(r.error().At("wind.csv").ToString().find("wind.csv:4:"), std::string::npos);

  bad = good;
  bad.replace(bad.size() - 2, 1, "-1");
  r = ReadWindCsv(head + bad);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().line, 3);
  EXPECT_NE(r.error().message.find("quality_flags"), std::string::npos) << r.error().message;

  bad = good;
  bad.replace(bad.size() - 2, 1, "4294967296");
  EXPECT_FALSE(ReadWindCsv(head + bad));

  r = ReadWindCsv(std::string(kHeaderRow) + ",time_unix_s\n");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("twice"), std::string::npos) << r.error().message;
}

}  // namespace
}  // namespace probecal::output
