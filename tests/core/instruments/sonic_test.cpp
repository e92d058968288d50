#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "probecal/core/instruments/sonic.hpp"

namespace probecal::instruments {
namespace {

constexpr double kNoon = 1780315200.0;  // 2026-06-01T12:00:00Z (calendar.timegm)

TEST(Sonic, ReadsIsoTimesAndCelsius) {
  auto file = ReadSonicFile(
      "# probecal.sonic v1\n# height_m: 10.5\n# site: mast A\n"
      "time,u_mps,v_mps,w_mps,t_degc\n"
      "2026-06-01T12:00:00.050Z,3.250,-1.500,0.125,21.5\n"
      "2026-06-01T12:00:00.100Z,3.5,-1.25,0.1,21.25\n"
      "2026-06-02T00:00:00Z,0,0,0,0\n");
  ASSERT_TRUE(file) << file.error().ToString();
  EXPECT_EQ(file->height_m, 10.5);
  EXPECT_EQ(file->site, "mast A");
  const flight::SonicSeries& s = file->series;
  ASSERT_EQ(s.size(), 3u);
  EXPECT_DOUBLE_EQ(s.time_unix_s[0], kNoon + 0.05);
  EXPECT_DOUBLE_EQ(s.time_unix_s[1], kNoon + 0.1);
  EXPECT_DOUBLE_EQ(s.time_unix_s[2], kNoon + 12 * 3600.0);
  EXPECT_EQ(s.u[0], 3.25);   // eastward
  EXPECT_EQ(s.v[0], -1.5);   // northward
  EXPECT_EQ(s.w[0], 0.125);  // upward
  ASSERT_EQ(s.temperature_k.size(), 3u);
  EXPECT_DOUBLE_EQ(s.temperature_k[0], 294.65);
}

TEST(Sonic, ReadsUnixSecondsAndKelvin) {
  auto s = ReadSonicCsv(
      "# probecal.sonic v1\ntime_unix_s,u_mps,v_mps,w_mps,t_k\n"
      "1780315200.05,1,2,3,290.5\n1780315200.1,1,2,3,290.25\n");
  ASSERT_TRUE(s) << s.error().ToString();
  ASSERT_EQ(s->size(), 2u);
  EXPECT_EQ(s->time_unix_s[0], 1780315200.05);
  EXPECT_EQ(s->temperature_k[1], 290.25);
  auto no_t = ReadSonicCsv("# probecal.sonic v1\ntime_unix_s,u_mps,v_mps,w_mps\n1,1,2,3\n");
  ASSERT_TRUE(no_t);
  EXPECT_TRUE(no_t->temperature_k.empty());
}

TEST(Sonic, ErrorsNameLineAndColumn) {
  struct Case {
    std::string body;
    std::int64_t line;
    const char* message;
  } cases[] = {
      {"time,u_mps,v_mps\n", 2, "missing column 'w_mps'"},
      {"time,u_mps,v_mps,w_mps,speed\n", 2, "unknown column 5"},
      {"time,time_unix_s,u_mps,v_mps,w_mps\n", 2, "duplicate column"},
      {"time,u_mps,v_mps,w_mps\n2026-06-01T12:00:00.050,1,2,3\n", 3,
       "column 1 (time): not an ISO 8601 UTC time: '2026-06-01T12:00:00.050'"},
      {"time,u_mps,v_mps,w_mps\n2026-02-30T12:00:00Z,1,2,3\n", 3, "not an ISO 8601"},
      {"time,u_mps,v_mps,w_mps\n2026-06-01T12:00:00Z,1,two,3\n", 3,
       "column 3 (v_mps): not a number: 'two'"},
      {"time,u_mps,v_mps,w_mps\n2026-06-01T12:00:00Z,1,2\n", 3, "expected 4 columns, found 3"},
      {"time,u_mps,v_mps,w_mps\n2026-06-01T12:00:00Z,1,2,3\n2026-06-01T12:00:00Z,1,2,3\n", 4,
       "time does not increase"},
      {"# height_m: tall\ntime,u_mps,v_mps,w_mps\n", 3, "height_m must be a number"},
  };
  for (const Case& c : cases) {
    auto r = ReadSonicCsv("# probecal.sonic v1\n" + c.body);
    ASSERT_FALSE(r) << c.body;
    EXPECT_EQ(r.error().line, c.line) << r.error().message;
    EXPECT_NE(r.error().message.find(c.message), std::string::npos) << r.error().message;
  }
  EXPECT_FALSE(ReadSonicCsv("# probecal.probe-daq v1\ntime,u_mps,v_mps,w_mps\n"));
}

flight::SonicSeries Series() {
  flight::SonicSeries s;
  for (int i = 0; i < 200; ++i) {
    s.time_unix_s.push_back(kNoon - 0.5 + 0.05 * i);  // crosses a second and a day boundary
    s.u.push_back(4.0 * std::sin(0.1 * i));
    s.v.push_back(-2.0 + 0.0137 * i);
    s.w.push_back(0.3 * std::cos(0.7 * i));
    s.temperature_k.push_back(288.15 + 0.01234 * i);
  }
  return s;
}

TEST(Sonic, WriterRoundTripsBothTimeFormatsAndUnits) {
  const flight::SonicSeries in = Series();
  for (const auto format : {SonicTimeFormat::kIso8601, SonicTimeFormat::kUnixSeconds}) {
    for (const auto unit : {SonicTemperatureUnit::kKelvin, SonicTemperatureUnit::kCelsius}) {
      SonicWriteOptions options{format, unit, 2.0, "tower"};
      ASSERT_TRUE(options.Validate());
      const std::string csv = WriteSonicCsv(in, options);
      auto file = ReadSonicFile(csv);
      ASSERT_TRUE(file) << file.error().ToString();
      EXPECT_EQ(file->height_m, 2.0);
      EXPECT_EQ(file->site, "tower");
      const flight::SonicSeries& out = file->series;
      ASSERT_EQ(out.size(), in.size());
      const double time_resolution = format == SonicTimeFormat::kIso8601 ? 0.5e-3 : 0.5e-6;
      for (std::size_t i = 0; i < in.size(); ++i) {
        EXPECT_NEAR(out.time_unix_s[i], in.time_unix_s[i], time_resolution + 1e-6);
        EXPECT_NEAR(out.u[i], in.u[i], 0.5e-3 + 1e-12);
        EXPECT_NEAR(out.v[i], in.v[i], 0.5e-3 + 1e-12);
        EXPECT_NEAR(out.w[i], in.w[i], 0.5e-3 + 1e-12);
        EXPECT_NEAR(out.temperature_k[i], in.temperature_k[i], 0.5e-3 + 1e-9);
      }
      EXPECT_EQ(WriteSonicCsv(out, options), csv);
    }
  }
}

TEST(Sonic, WriterFormatIsExact) {
  flight::SonicSeries s;
  s.time_unix_s = {kNoon + 0.05};
  s.u = {1.0};
  s.v = {-0.0004};
  s.w = {2.5};
  EXPECT_EQ(WriteSonicCsv(s),
            "# probecal.sonic v1\ntime,u_mps,v_mps,w_mps\n2026-06-01T12:00:00.050Z,1.000,-0.000,"
            "2.500\n");
}

}  // namespace
}  // namespace probecal::instruments
