// ReadULog on the four real PX4 logs of pyulog's test suite (tests/data/flight/px4/SOURCE.txt).
// Expected numbers come from two independent places:
//   - "reference decoder": tests/core/ulog/ulog_reference.py (python struct, written from the
//     ULog specification), run on the same file; the command is given next to the numbers;
//   - "pyulog": the expected outputs pyulog's own tests keep (github.com/PX4/pyulog
//     test/sample_info.txt, test/sample_log_small_messages.txt), i.e. another implementation.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "probecal/core/ulog/ulog_reader.hpp"
#include "ulog_test_util.hpp"

namespace probecal::ulog {
namespace {

using testing::FindColumn;
using testing::FindTopic;
using testing::LoadFixture;

logs::FlightLog ReadFixture(const std::string& name, const ULogReadOptions& options = {}) {
  const std::string bytes = LoadFixture(name);
  EXPECT_FALSE(bytes.empty()) << name;
  auto log = ReadULog(bytes, options);
  EXPECT_TRUE(log.has_value()) << name << ": " << (log ? "" : log.error().ToString());
  return log ? std::move(*log) : logs::FlightLog{};
}

void ExpectCleanDiagnostics(const logs::FlightLog& log) {
  EXPECT_EQ(log.diagnostics.skipped_bytes, 0u);
  EXPECT_EQ(log.diagnostics.resync_events, 0u);
  EXPECT_EQ(log.diagnostics.truncated_tail, 0u);
  EXPECT_EQ(log.diagnostics.unknown_records, 0u);
}

double Rate(const logs::LogMessage& message) {
  const auto& t = message.time_s;
  return static_cast<double>(t.size() - 1) / (t.back() - t.front());
}

TEST(ULogReader, SampleLogSmallInfoParametersAndText) {
  const auto log = ReadFixture("sample_log_small.ulg");
  EXPECT_EQ(log.format, "ulog");
  EXPECT_EQ(log.diagnostics.bytes, 921631u);
  ExpectCleanDiagnostics(log);
  EXPECT_EQ(log.info.at("ulog_version"), "1");
  EXPECT_EQ(log.info.at("ulog_start_time_us"), "20309082");
  EXPECT_EQ(log.info.at("sys_name"), "PX4");
  EXPECT_EQ(log.info.at("ver_hw"), "CUBEPILOT_CUBEORANGE");
  EXPECT_EQ(log.info.at("ver_sw_branch"), "v1.11.2_w_rc_sysid");
  EXPECT_EQ(log.info.at("ver_sw_release"), "17498624");  // 0x010B0200: v1.11.2
  EXPECT_EQ(log.info.at("ver_data_format"), "1");
  // 'M' multi-info: 31 parts of one key, the first "vehicle_imu: gyro data gap: 1 events".
  const std::string& perf = log.info.at("perf_counter_preflight");
  EXPECT_TRUE(perf.starts_with("vehicle_imu: gyro data gap: 1 events\nvehicle_imu: gyro update"));
  // SOURCE.txt and the reference decoder (--params FW_AIRSPD_TRIM SYS_AUTOSTART MAV_TYPE).
  EXPECT_EQ(log.parameters.at("FW_AIRSPD_TRIM"), 23.0);
  EXPECT_EQ(log.parameters.at("SYS_AUTOSTART"), 13014.0);
  EXPECT_EQ(log.parameters.at("MAV_TYPE"), 22.0);  // standard VTOL
  EXPECT_EQ(log.parameters.at("SENS_BOARD_ROT"), 4.0);
  // pyulog test/sample_log_small_messages.txt: "0:00:22 INFO: [commander] Takeoff detected", ...
  ASSERT_EQ(log.text_messages.size(), 3u);
  EXPECT_EQ(log.text_messages[0], "22.683736 s INFO: [commander] Takeoff detected");
  EXPECT_EQ(log.text_messages[1], "23.827776 s INFO: [commander] Landing detected");
  EXPECT_EQ(log.text_messages[2], "25.829685 s INFO: [commander] Disarmed by landing");
  EXPECT_EQ(log.diagnostics.dropouts, 1u);  // one 'O' of 30 ms at byte 65531
  EXPECT_DOUBLE_EQ(log.diagnostics.dropout_ms, 30.0);
}

TEST(ULogReader, SampleLogSmallAttitudeRowsMatchReferenceDecoder) {
  const auto log = ReadFixture("sample_log_small.ulg");
  const auto* attitude = FindTopic(log, "vehicle_attitude");
  ASSERT_NE(attitude, nullptr);
  // reference decoder: `ulog_reference.py sample_log_small.ulg vehicle_attitude 0 1000`
  ASSERT_EQ(attitude->rows(), 1298u);
  EXPECT_NEAR(Rate(*attitude), 199.66, 0.01);  // SOURCE.txt: ~200 Hz
  EXPECT_DOUBLE_EQ(attitude->time_s[0], 20.326716);
  EXPECT_DOUBLE_EQ(attitude->time_s[1000], 25.371131);
  const auto* q0 = FindColumn(*attitude, "q[0]");
  const auto* q3 = FindColumn(*attitude, "q[3]");
  const auto* counter = FindColumn(*attitude, "quat_reset_counter");
  ASSERT_TRUE(q0 && q3 && counter);
  EXPECT_FLOAT_EQ(static_cast<float>(q0->values[0]), 0.9926282167434692f);
  EXPECT_FLOAT_EQ(static_cast<float>(q3->values[0]), 0.12082850188016891f);
  EXPECT_FLOAT_EQ(static_cast<float>(q3->values[1000]), 0.024647405371069908f);
  EXPECT_EQ(counter->values[0], 2.0);
  EXPECT_EQ(q0->unit, "");
  // Columns: timestamp, q[0..3], delta_q_reset[0..3], quat_reset_counter; the trailing
  // uint8_t[7] _padding0 is neither logged nor a column.
  EXPECT_EQ(attitude->columns.size(), 10u);
  EXPECT_EQ(FindColumn(*attitude, "_padding0"), nullptr);
  EXPECT_EQ(FindColumn(*attitude, "timestamp")->unit, "us");
  // Every quaternion has norm 1 (float precision).
  const auto* q1 = FindColumn(*attitude, "q[1]");
  const auto* q2 = FindColumn(*attitude, "q[2]");
  for (std::size_t i = 0; i < attitude->rows(); ++i) {
    const double norm = std::sqrt(q0->values[i] * q0->values[i] + q1->values[i] * q1->values[i] +
                                  q2->values[i] * q2->values[i] + q3->values[i] * q3->values[i]);
    ASSERT_NEAR(norm, 1.0, 1e-6) << "row " << i;
  }
}

TEST(ULogReader, SampleLogSmallOtherTopicsUnitsAndNestedTypes) {
  const auto log = ReadFixture("sample_log_small.ulg");
  // reference decoder: airspeed 595 rows at 91.3 Hz, first IAS -2.361255407333374 m/s.
  const auto* airspeed = FindTopic(log, "airspeed");
  ASSERT_NE(airspeed, nullptr);
  EXPECT_EQ(airspeed->rows(), 595u);
  EXPECT_NEAR(Rate(*airspeed), 91.34, 0.01);
  const auto* ias = FindColumn(*airspeed, "indicated_airspeed_m_s");
  ASSERT_NE(ias, nullptr);
  EXPECT_FLOAT_EQ(static_cast<float>(ias->values[0]), -2.361255407333374f);
  EXPECT_EQ(ias->unit, "m/s");
  // vehicle_air_data row 0: 100294.4921875 Pa, 86.15018463134766 m, 36.369998931884766 degC.
  const auto* air = FindTopic(log, "vehicle_air_data");
  ASSERT_NE(air, nullptr);
  EXPECT_EQ(air->rows(), 120u);
  EXPECT_EQ(FindColumn(*air, "baro_pressure_pa")->values[0], 100294.4921875);
  EXPECT_EQ(FindColumn(*air, "baro_pressure_pa")->unit, "Pa");
  EXPECT_EQ(FindColumn(*air, "baro_alt_meter")->unit, "m");
  EXPECT_EQ(FindColumn(*air, "baro_temp_celcius")->unit, "degC");
  EXPECT_EQ(FindColumn(*air, "baro_device_id")->values[0], 3997706.0);
  // Nested: position_setpoint_triplet = 3 x position_setpoint (each with its own 7 bytes of
  // padding, kept inside the nesting); next.timestamp 1425101 differs from current's 1425100.
  const auto* triplet = FindTopic(log, "position_setpoint_triplet");
  ASSERT_NE(triplet, nullptr);
  ASSERT_EQ(triplet->rows(), 1u);
  EXPECT_EQ(FindColumn(*triplet, "previous.timestamp")->values[0], 1425100.0);
  EXPECT_EQ(FindColumn(*triplet, "current.timestamp")->values[0], 1425100.0);
  EXPECT_EQ(FindColumn(*triplet, "next.timestamp")->values[0], 1425101.0);
  EXPECT_EQ(FindColumn(*triplet, "next.loiter_radius")->values[0], 100.0);
  EXPECT_EQ(FindColumn(*triplet, "next.acceptance_radius")->values[0], 3.0);
  EXPECT_EQ(FindColumn(*triplet, "current.cruising_speed")->values[0], -1.0);
  EXPECT_EQ(FindColumn(*triplet, "next.type")->values[0], 5.0);
  EXPECT_TRUE(std::isnan(FindColumn(*triplet, "current.lat")->values[0]));
  EXPECT_EQ(FindColumn(*triplet, "previous._padding0"), nullptr);
  // Arrays of a nested type: telemetry_status heartbeats[0..3].
  const auto* telemetry = FindTopic(log, "telemetry_status");
  ASSERT_NE(telemetry, nullptr);
  EXPECT_NE(FindColumn(*telemetry, "heartbeats[3].system_id"), nullptr);
  EXPECT_EQ(FindColumn(*telemetry, "streams")->values[7], 47.0);
  // Multi-instance topics: one message per multi_id.
  EXPECT_NE(FindTopic(log, "differential_pressure", 1), nullptr);
  EXPECT_NE(FindTopic(log, "wind_estimate", 1), nullptr);
  EXPECT_EQ(FindTopic(log, "wind_estimate", 1)->instance, 1);
}

TEST(ULogReader, SampleUlgVersionZeroWithoutFlagBits) {
  const auto log = ReadFixture("sample.ulg");
  ExpectCleanDiagnostics(log);
  EXPECT_EQ(log.info.at("ulog_version"), "0");
  EXPECT_EQ(log.info.count("ulog_incompat_flags"), 0u);  // no 'B' message in a 2016 file
  EXPECT_EQ(log.info.at("ver_hw"), "AUAV_X21");
  EXPECT_EQ(log.info.at("sys_name"), "PX4");
  EXPECT_EQ(log.info.at("ver_sw"), "fd483321a5cf50ead91164356d15aa474643aa73");
  // pyulog test/sample_info.txt: 15 topics with data, row counts, 4 dropouts (max 62 ms).
  EXPECT_EQ(log.messages.size(), 15u);
  const auto rows = [&](const char* topic) {
    const auto* message = FindTopic(log, topic);
    return message ? message->rows() : 0u;
  };
  EXPECT_EQ(rows("vehicle_attitude"), 6461u);
  EXPECT_EQ(rows("sensor_combined"), 17070u);
  EXPECT_EQ(rows("actuator_outputs"), 1311u);
  EXPECT_EQ(rows("estimator_status"), 1311u);
  EXPECT_EQ(rows("vehicle_status"), 294u);
  EXPECT_EQ(rows("cpuload"), 69u);
  EXPECT_EQ(log.diagnostics.dropouts, 4u);
  EXPECT_DOUBLE_EQ(log.diagnostics.dropout_ms, 0.0 + 26.0 + 31.0 + 62.0);
  const auto* attitude = FindTopic(log, "vehicle_attitude");
  EXPECT_NEAR(Rate(*attitude), 93.74, 0.01);  // SOURCE.txt: ~94 Hz
  EXPECT_EQ(attitude->columns.size(), 8u);    // timestamp, 3 rates, q[4]; _padding0 dropped
  // reference decoder: `ulog_reference.py sample.ulg vehicle_attitude 0`
  EXPECT_FLOAT_EQ(static_cast<float>(FindColumn(*attitude, "q[3]")->values[0]),
                  -0.2910595238208771f);
  EXPECT_EQ(FindColumn(*attitude, "rollspeed")->unit, "");
  // 4 'L' messages; the 'P' messages of the data section that change a value are noted too.
  int logged = 0;
  int changes = 0;
  for (const auto& line : log.text_messages) {
    if (line.find(" ERROR: [sensors] no barometer found on /dev/baro0 (2)") != std::string::npos) {
      ++logged;
    }
    if (line.find(" PARAM: ") != std::string::npos) ++changes;
  }
  EXPECT_EQ(logged, 4);
  EXPECT_EQ(log.text_messages.size(), 4u + static_cast<std::size_t>(changes));
  EXPECT_EQ(log.text_messages[0], "158.196367 s PARAM: COM_AUTOS_PAR = 0");
  EXPECT_EQ(log.text_messages[1],
            "158.215813 s ERROR: [sensors] no barometer found on /dev/baro0 (2)");
  EXPECT_EQ(changes, 4);  // COM_AUTOS_PAR 1 -> 0 -> 1 -> 0 -> 1
  EXPECT_EQ(log.text_messages[6], "176.399907 s PARAM: COM_AUTOS_PAR = 1");
  EXPECT_EQ(log.parameters.at("COM_AUTOS_PAR"), 1.0);  // the latest value
  EXPECT_EQ(log.parameters.at("SYS_AUTOSTART"), 10020.0);
  EXPECT_EQ(log.parameters.at("FW_AIRSPD_TRIM"), 15.0);
}

TEST(ULogReader, SampleAppendedMultipleReadsEveryAppendedPart) {
  const auto log = ReadFixture("sample_appended_multiple.ulg");
  ExpectCleanDiagnostics(log);
  EXPECT_EQ(log.info.at("ulog_incompat_flags"), "1");  // DATA_APPENDED
  EXPECT_EQ(log.info.at("ulog_appended_offsets"), "434369 451825 469281");
  EXPECT_EQ(log.info.at("ver_hw"), "PX4FMU_V4PRO");
  EXPECT_EQ(log.info.at("ver_sw_branch"), "ulog_crash_dump");
  // Each appended part holds one 'M' hardfault_plain of char[17424]: three fault logs.
  const std::string& faults = log.info.at("hardfault_plain");
  EXPECT_TRUE(faults.starts_with("[hardfault_log] -- 2000-01-01-00:00:36 Begin Fault Log --"));
  EXPECT_NE(faults.find("2000-01-01-00:00:57 Begin Fault Log"), std::string::npos);
  EXPECT_NE(faults.find("2000-01-01-00:01:16 Begin Fault Log"), std::string::npos);
  EXPECT_EQ(log.info.at("perf_counter_preflight-05"), "mavlink_txe: 569 events");
  // reference decoder: vehicle_attitude 306 rows, wind_estimate 95.
  EXPECT_EQ(FindTopic(log, "vehicle_attitude")->rows(), 306u);
  EXPECT_EQ(FindTopic(log, "wind_estimate")->rows(), 95u);
  ASSERT_EQ(log.text_messages.size(), 1u);
  EXPECT_EQ(
      log.text_messages[0],
      "11.912381 s WARNING: [commander_tests] Not ready to fly: Sensors not set up correctly");
}

TEST(ULogReader, SampleTaggedLoggingAndDefaultParameters) {
  const auto log = ReadFixture("sample_logging_tagged_and_default_params.ulg");
  ExpectCleanDiagnostics(log);
  EXPECT_EQ(log.info.at("ver_hw"), "PX4_SITL");
  EXPECT_EQ(log.info.at("sys_os_name"), "Linux");
  EXPECT_EQ(log.info.at("ulog_compat_flags"), "1");  // DEFAULT_PARAMETERS
  int tagged = 0;
  for (const auto& line : log.text_messages) {
    if (line == "0.280000 s INFO tag 1: tagged message test") ++tagged;
  }
  EXPECT_EQ(tagged, 3);
  EXPECT_EQ(log.text_messages.size(), 7u);  // 4 'L' + 3 'C'
  EXPECT_EQ(log.text_messages[3],
            "0.280000 s INFO: [logger] Opened full log file: ./log/2022-04-29/08_45_27.ulg");
  // 'Q': default_types 1 = system default, 3 = system and airframe default.
  EXPECT_EQ(log.info.at("param_default.system.COM_CPU_MAX"), "90");
  EXPECT_EQ(log.info.count("param_default.airframe.COM_CPU_MAX"), 0u);
  EXPECT_EQ(log.info.at("param_default.system.CAL_ACC0_PRIO"), "-1");
  EXPECT_EQ(log.info.at("param_default.airframe.CAL_ACC0_PRIO"), "-1");
  EXPECT_EQ(log.parameters.at("SYS_AUTOSTART"), 10016.0);
  // Multi-EKF: estimator_status multi_id 0..5 subscribed, 0..2 with data.
  ASSERT_NE(FindTopic(log, "estimator_status", 2), nullptr);
  EXPECT_EQ(FindTopic(log, "estimator_status", 2)->rows(), 53u);
  EXPECT_EQ(FindTopic(log, "estimator_status", 3), nullptr);
  const auto* gps = FindTopic(log, "vehicle_gps_position");
  ASSERT_NE(gps, nullptr);
  EXPECT_EQ(gps->rows(), 190u);
  EXPECT_NEAR(Rate(*gps), 19.23, 0.01);  // SOURCE.txt: 19 Hz
}

TEST(ULogReader, OptionsDefaultParametersAndUnitsCanBeSwitchedOff) {
  ULogReadOptions options;
  options.default_parameters_in_info = false;
  options.infer_units = false;
  const auto log = ReadFixture("sample_logging_tagged_and_default_params.ulg", options);
  EXPECT_EQ(log.info.count("param_default.system.COM_CPU_MAX"), 0u);
  const auto* gps = FindTopic(log, "vehicle_gps_position");
  ASSERT_NE(gps, nullptr);
  EXPECT_EQ(FindColumn(*gps, "vel_n_m_s")->unit, "");
}

TEST(ULogReader, TopicFilterKeepsOnlyTheNamedTopics) {
  ULogReadOptions options;
  options.topics = {"vehicle_attitude", "airspeed"};
  const auto log = ReadFixture("sample_log_small.ulg", options);
  ASSERT_EQ(log.messages.size(), 2u);
  EXPECT_EQ(log.messages[0].name, "airspeed");
  EXPECT_EQ(log.messages[1].name, "vehicle_attitude");
  EXPECT_EQ(log.messages[1].rows(), 1298u);
  EXPECT_EQ(log.parameters.at("FW_AIRSPD_TRIM"), 23.0);
}

TEST(ULogReader, InferredUnitsFromPx4Suffixes) {
  EXPECT_EQ(InferULogUnit("vel_n_m_s"), "m/s");
  EXPECT_EQ(InferULogUnit("accelerometer_m_s2[2]"), "m/s^2");
  EXPECT_EQ(InferULogUnit("gyro_rad"), "rad");
  EXPECT_EQ(InferULogUnit("xyz_rad_s"), "rad/s");
  EXPECT_EQ(InferULogUnit("previous.alt_m"), "m");
  EXPECT_EQ(InferULogUnit("baro_alt_meter"), "m");
  EXPECT_EQ(InferULogUnit("baro_pressure_pa"), "Pa");
  EXPECT_EQ(InferULogUnit("air_temperature_celsius"), "degC");
  EXPECT_EQ(InferULogUnit("magnetometer_ga[0]"), "gauss");
  EXPECT_EQ(InferULogUnit("time_utc_usec"), "us");
  EXPECT_EQ(InferULogUnit("timestamp"), "us");
  EXPECT_EQ(InferULogUnit("voltage_v"), "V");
  EXPECT_EQ(InferULogUnit("heading_deg"), "deg");
  EXPECT_EQ(InferULogUnit("lat"), "");
  EXPECT_EQ(InferULogUnit("_m"), "");  // a bare suffix is not a name
  EXPECT_EQ(InferULogUnit("q[0]"), "");
}

}  // namespace
}  // namespace probecal::ulog
