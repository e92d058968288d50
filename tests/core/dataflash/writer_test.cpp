// DataFlashWriter and EncodeAutopilotDataFlash: round trips through ReadDataFlash and
// ExtractAutopilot within the resolution of each field, GPS time, validation errors.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "probecal/core/dataflash/autopilot.hpp"
#include "probecal/core/dataflash/gps_time.hpp"
#include "probecal/core/dataflash/reader.hpp"
#include "probecal/core/dataflash/writer.hpp"

namespace probecal::dataflash {
namespace {

flight::AutopilotSeries MakeSeries() {
  flight::AutopilotSeries s;
  for (int i = 0; i < 250; ++i) {  // 10 s at 25 Hz
    const double t = 2.0 + 0.04 * i;
    s.attitude.time_s.push_back(t);
    s.attitude.roll_deg.push_back(30.0 * std::sin(0.5 * t));
    s.attitude.pitch_deg.push_back(5.0 + 3.0 * std::cos(0.3 * t));
    s.attitude.yaw_deg.push_back(std::fmod(340.0 + 4.123 * t, 360.0));  // crosses 360
  }
  for (int i = 0; i < 50; ++i) {  // 5 Hz
    const double t = 2.01 + 0.2 * i;
    s.gps.time_s.push_back(t);
    s.gps.lat_deg.push_back(51.6418239 + 1e-5 * i);
    s.gps.lon_deg.push_back(-2.5260246 - 2e-5 * i);
    s.gps.alt_m.push_back(120.37 + 0.1 * i);
    s.gps.vn.push_back(12.0 * std::cos(0.1 * i));
    s.gps.ve.push_back(-7.0 * std::sin(0.1 * i) - 3.0);
    s.gps.vd.push_back(-0.4 + 0.01 * i);
    s.gps.utc_s.push_back(i < 3 ? NAN : 1754702411.2 + 0.2 * i);  // no fix at first
    s.gps.status.push_back(i < 3 ? 1 : 3);
  }
  for (int i = 0; i < 100; ++i) {  // 10 Hz
    const double t = 2.02 + 0.1 * i;
    s.airspeed.time_s.push_back(t);
    s.airspeed.airspeed_mps.push_back(18.0 + 0.01 * i);
    s.airspeed.diff_pressure_pa.push_back(198.4 + 0.1 * i);
    s.baro.time_s.push_back(t + 0.001);
    s.baro.pressure_pa.push_back(95123.4 - i);
    s.baro.altitude_m.push_back(110.0 + 0.1 * i);
    s.baro.temperature_k.push_back(290.15 + 0.013 * i);
  }
  return s;
}

void ExpectRoundTrip(const flight::AutopilotSeries& in, const flight::AutopilotSeries& out,
                     double attitude_tolerance) {
  ASSERT_EQ(out.attitude.time_s.size(), in.attitude.time_s.size());
  for (std::size_t i = 0; i < in.attitude.time_s.size(); ++i) {
    EXPECT_NEAR(out.attitude.time_s[i], in.attitude.time_s[i], 0.5e-6);
    EXPECT_NEAR(out.attitude.roll_deg[i], in.attitude.roll_deg[i], attitude_tolerance);
    EXPECT_NEAR(out.attitude.pitch_deg[i], in.attitude.pitch_deg[i], attitude_tolerance);
    const double yaw_error =
        std::remainder(out.attitude.yaw_deg[i] - in.attitude.yaw_deg[i], 360.0);
    EXPECT_NEAR(yaw_error, 0.0, attitude_tolerance) << i;
  }
  ASSERT_EQ(out.gps.time_s.size(), in.gps.time_s.size());
  for (std::size_t i = 0; i < in.gps.time_s.size(); ++i) {
    EXPECT_NEAR(out.gps.time_s[i], in.gps.time_s[i], 0.5e-6);
    EXPECT_NEAR(out.gps.lat_deg[i], in.gps.lat_deg[i], 0.51e-7);
    EXPECT_NEAR(out.gps.lon_deg[i], in.gps.lon_deg[i], 0.51e-7);
    EXPECT_NEAR(out.gps.alt_m[i], in.gps.alt_m[i], 0.0051);
    EXPECT_NEAR(out.gps.vn[i], in.gps.vn[i], 1e-5);  // Spd, GCrs as float32
    EXPECT_NEAR(out.gps.ve[i], in.gps.ve[i], 1e-5);
    EXPECT_NEAR(out.gps.vd[i], in.gps.vd[i], 1e-6);
    EXPECT_EQ(out.gps.status[i], in.gps.status[i]);
    if (std::isnan(in.gps.utc_s[i])) {
      EXPECT_TRUE(std::isnan(out.gps.utc_s[i])) << i;
    } else {
      EXPECT_NEAR(out.gps.utc_s[i], in.gps.utc_s[i], 0.5e-3) << i;  // GMS in ms
    }
  }
  ASSERT_TRUE(out.utc_minus_boot_s.has_value());
  EXPECT_NEAR(*out.utc_minus_boot_s, in.gps.utc_s[3] - in.gps.time_s[3], 1e-3);
  ASSERT_EQ(out.airspeed.time_s.size(), in.airspeed.time_s.size());
  ASSERT_EQ(out.baro.time_s.size(), in.baro.time_s.size());
  for (std::size_t i = 0; i < in.airspeed.time_s.size(); ++i) {
    EXPECT_NEAR(out.airspeed.airspeed_mps[i], in.airspeed.airspeed_mps[i], 1e-5);
    EXPECT_NEAR(out.airspeed.diff_pressure_pa[i], in.airspeed.diff_pressure_pa[i], 1e-4);
    EXPECT_NEAR(out.baro.pressure_pa[i], in.baro.pressure_pa[i], 0.01);  // float32 near 1e5
    EXPECT_NEAR(out.baro.altitude_m[i], in.baro.altitude_m[i], 1e-4);
    EXPECT_NEAR(out.baro.temperature_k[i], in.baro.temperature_k[i], 0.0051);  // c: 0.01 degC
  }
}

TEST(DataFlashWriter, AutopilotRoundTripCentidegreeLayout) {
  const flight::AutopilotSeries in = MakeSeries();
  const std::string bytes = EncodeAutopilotDataFlash(in, {});
  auto log = ReadDataFlash(bytes);
  ASSERT_TRUE(log.has_value()) << log.error().ToString();
  EXPECT_EQ(log->diagnostics.skipped_bytes, 0u);
  EXPECT_EQ(log->info.at("firmware"), "ArduPlane V4.2.3 (probecal synthetic)");
  const logs::LogMessage* fmt = log->Find("FMT");
  ASSERT_NE(fmt, nullptr);
  bool found_att = false;
  for (std::size_t i = 0; i < fmt->rows(); ++i) {
    if (fmt->Find("Name")->text[i] == "ATT") {
      found_att = true;
      EXPECT_EQ(fmt->Find("Format")->text[i], "QccccCCCCB");
      EXPECT_EQ(fmt->Find("Length")->values[i], 28.0);
    }
    if (fmt->Find("Name")->text[i] == "GPS") {
      EXPECT_EQ(fmt->Find("Format")->text[i], "QBBIHBcLLeffffB");
      EXPECT_EQ(fmt->Find("Length")->values[i], 51.0);
    }
  }
  EXPECT_TRUE(found_att);
  auto out = ExtractAutopilot(*log);
  ASSERT_TRUE(out.has_value()) << out.error().ToString();
  ExpectRoundTrip(in, *out, 0.005 + 1e-9);
}

TEST(DataFlashWriter, AutopilotRoundTripFloatAttitudeLayout) {
  const flight::AutopilotSeries in = MakeSeries();
  DataFlashWriteOptions options;
  options.float_attitude = true;
  auto log = ReadDataFlash(EncodeAutopilotDataFlash(in, options));
  ASSERT_TRUE(log.has_value());
  const logs::LogMessage* att = log->Find("ATT");
  ASSERT_NE(att, nullptr);
  EXPECT_EQ(att->columns.size(), 8u);  // TimeUS + 6 floats + AEKF: ErrRP/ErrYaw gone
  EXPECT_EQ(att->Find("ErrRP"), nullptr);
  EXPECT_EQ(att->Find("Roll")->unit, "deg");
  EXPECT_EQ(att->Find("Roll")->values[7],
            static_cast<double>(static_cast<float>(in.attitude.roll_deg[7])));
  auto out = ExtractAutopilot(*log);
  ASSERT_TRUE(out.has_value());
  ExpectRoundTrip(in, *out, 2e-5);  // float32 of values below 360
}

TEST(DataFlashWriter, GpsTimeWorkedValueAndLeapSeconds) {
  // REFERENCE 1.5: GWk 2378, GMS 523229200 -> 1754702411.2 s (2025-08-09 01:20:11.2 UTC).
  auto utc = GpsToUnixSeconds(2378, 523229.2);
  ASSERT_TRUE(utc.has_value());
  EXPECT_NEAR(*utc, 1754702411.2, 1e-6);
  EXPECT_FALSE(GpsToUnixSeconds(0, 1000.0).has_value());  // no fix
  EXPECT_FALSE(GpsToUnixSeconds(2000, 604800.0).has_value());
  EXPECT_EQ(GpsLeapSecondsAtUtc(1341100800.0 - 1), 15);  // 2012-06-30T23:59:59Z
  EXPECT_EQ(GpsLeapSecondsAtUtc(1341100800.0), 16);      // 2012-07-01
  EXPECT_EQ(GpsLeapSecondsAtUtc(1435708800.0), 17);      // 2015-07-01
  EXPECT_EQ(GpsLeapSecondsAtUtc(1483228800.0 - 1), 17);
  EXPECT_EQ(GpsLeapSecondsAtUtc(1483228800.0), 18);  // 2017-01-01
  // 2014-01-01T00:00:00Z = 1388534400: GPS week 1773 (from Sunday 2013-12-29), 259216 s (3 days +
  // 16 leap seconds).
  auto gps = UnixToGps(1388534400.0);
  ASSERT_TRUE(gps.has_value());
  EXPECT_EQ(gps->week, 1773);
  EXPECT_NEAR(gps->time_of_week_s, 3 * 86400.0 + 16.0, 1e-6);
  EXPECT_NEAR(*GpsToUnixSeconds(gps->week, gps->time_of_week_s), 1388534400.0, 1e-6);
  auto back = UnixToGps(1754702411.2);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->week, 2378);
  EXPECT_NEAR(back->time_of_week_s, 523229.2, 1e-6);
  EXPECT_FALSE(UnixToGps(100.0).has_value());
}

TEST(DataFlashWriter, DefineAndAppendValidate) {
  DataFlashWriter writer;
  EXPECT_FALSE(writer.Define({"TOOLONG", "Qf", {"TimeUS", "A"}, "", ""}).has_value());
  EXPECT_FALSE(writer.Define({"X", "Qy", {"TimeUS", "A"}, "", ""}).has_value());  // 'y' unknown
  EXPECT_FALSE(writer.Define({"X", "Qf", {"TimeUS"}, "", ""}).has_value());
  EXPECT_FALSE(writer.Define({"X", "Qf", {"TimeUS", "A"}, "s", "F"}).has_value());
  ASSERT_TRUE(writer.Define({"X", "QcB", {"TimeUS", "A", "B"}, "sd-", "FB-"}).has_value());
  EXPECT_FALSE(writer.Define({"X", "Qf", {"TimeUS", "A"}, "", ""}).has_value());  // twice
  EXPECT_FALSE(writer.Append("Y", std::vector<double>{1.0}).has_value());
  EXPECT_FALSE(writer.Append("X", std::vector<double>{1.0, 2.0}).has_value());
  auto range = writer.Append("X", std::vector<double>{1.0, 400.0, 1.0});  // 'c' holds +-327.67
  ASSERT_FALSE(range.has_value());
  EXPECT_NE(range.error().message.find("X field 1"), std::string::npos);
  EXPECT_FALSE(writer.Append("X", std::vector<double>{1.0, 1.0, NAN}).has_value());
  EXPECT_FALSE(writer.Append("X", std::vector<double>{1.0, 1.0, 256.0}).has_value());
  EXPECT_TRUE(writer.Append("X", std::vector<double>{1.0, -1.5, 255.0}).has_value());
  DataFlashWriteOptions options;
  options.firmware = std::string(65, 'a');
  EXPECT_FALSE(options.Validate().has_value());
}

TEST(DataFlashWriter, TextFieldsParametersAndMessages) {
  DataFlashWriter writer;
  ASSERT_TRUE(writer.Define({"PARM", "QNf", {"TimeUS", "Name", "Value"}, "s--", "F--"}));
  ASSERT_TRUE(writer.Define({"MSG", "QZ", {"TimeUS", "Message"}, "s-", "F-"}));
  const std::string names[] = {"ARSPD_TYPE", "SIXTEEN_CHARS_XY"};
  ASSERT_TRUE(writer.Append("PARM", std::vector<double>{0.5, 1.0}, std::span(names, 1)));
  ASSERT_TRUE(writer.Append("PARM", std::vector<double>{0.6, 0.25}, std::span(names + 1, 1)));
  const std::string text[] = {"ArduCopter V4.5.7, with, commas"};
  ASSERT_TRUE(writer.Append("MSG", std::vector<double>{0.7}, text));
  auto log = ReadDataFlash(writer.bytes());
  ASSERT_TRUE(log.has_value());
  EXPECT_EQ(log->parameters.at("ARSPD_TYPE"), 1.0);
  EXPECT_EQ(log->parameters.at("SIXTEEN_CHARS_XY"), 0.25);  // fills N with no NUL
  ASSERT_EQ(log->text_messages.size(), 1u);
  EXPECT_EQ(log->text_messages[0], text[0]);
  EXPECT_EQ(log->info.at("firmware"), text[0]);
}

}  // namespace
}  // namespace probecal::dataflash
