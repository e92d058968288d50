#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "probecal/core/instruments/vn300.hpp"

namespace probecal::instruments {
namespace {

flight::InsSeries Flight(std::size_t n, bool gps, bool status) {
  flight::InsSeries s;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 12.0 + 0.0025 * static_cast<double>(i);  // 400 Hz
    s.time_s.push_back(t);
    if (gps) s.gps_time_s.push_back(1.4e9 + t + 0.123456789);
    s.yaw_deg.push_back(-179.0 + 3.3 * static_cast<double>(i));
    s.pitch_deg.push_back(2.0 + 0.01 * static_cast<double>(i));
    s.roll_deg.push_back(-25.0 + 0.5 * static_cast<double>(i));
    s.p_rad_s.push_back(0.01 * std::sin(t));
    s.q_rad_s.push_back(-0.02 * std::cos(t));
    s.r_rad_s.push_back(0.3);
    s.lat_deg.push_back(60.8923753 + 1e-7 * static_cast<double>(i));
    s.lon_deg.push_back(68.6848852 - 1e-7 * static_cast<double>(i));
    s.alt_m.push_back(120.25 + 0.001 * static_cast<double>(i));
    s.vn.push_back(18.0);
    s.ve.push_back(-4.5);
    s.vd.push_back(0.25);
    if (status) s.ins_status.push_back(static_cast<std::uint16_t>(0x0006 | ((i % 2) << 8)));
  }
  return s;
}

std::string Packet(const Vn300Packet& p) {
  const auto bytes = EncodeVn300Packet(p);
  return std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

TEST(Vn300Stream, WriterRoundTripsToTheFormatResolution) {
  const flight::InsSeries in = Flight(40, true, true);
  const std::string bytes = EncodeVn300Binary(in);
  // TimeStartup 8 + TimeGps 8 + YPR 12 + rate 12 + position 24 + velocity 12 + status 2.
  EXPECT_EQ(bytes.size(), 40u * (1 + 1 + 2 + 78 + 2));
  auto r = ReadVn300Stream(bytes);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->packets, 40u);
  EXPECT_EQ(r->skipped_bytes, 0u);
  EXPECT_EQ(r->crc_failures, 0u);
  const flight::InsSeries& out = r->ins;
  ASSERT_EQ(out.size(), 40u);
  ASSERT_EQ(out.gps_time_s.size(), 40u);
  ASSERT_EQ(out.ins_status.size(), 40u);
  for (std::size_t i = 0; i < 40; ++i) {
    EXPECT_NEAR(out.time_s[i], in.time_s[i], 0.5e-9 + 1e-15 * in.time_s[i]);
    EXPECT_NEAR(out.gps_time_s[i], in.gps_time_s[i], 0.5e-9 + 4e-16 * in.gps_time_s[i]);
    EXPECT_EQ(out.yaw_deg[i], static_cast<double>(static_cast<float>(in.yaw_deg[i])));
    EXPECT_EQ(out.pitch_deg[i], static_cast<double>(static_cast<float>(in.pitch_deg[i])));
    EXPECT_EQ(out.roll_deg[i], static_cast<double>(static_cast<float>(in.roll_deg[i])));
    EXPECT_EQ(out.p_rad_s[i], static_cast<double>(static_cast<float>(in.p_rad_s[i])));
    EXPECT_EQ(out.q_rad_s[i], static_cast<double>(static_cast<float>(in.q_rad_s[i])));
    EXPECT_EQ(out.r_rad_s[i], static_cast<double>(static_cast<float>(in.r_rad_s[i])));
    EXPECT_EQ(out.lat_deg[i], in.lat_deg[i]);  // f64 on the wire
    EXPECT_EQ(out.lon_deg[i], in.lon_deg[i]);
    EXPECT_EQ(out.alt_m[i], in.alt_m[i]);
    EXPECT_EQ(out.vn[i], 18.0);
    EXPECT_EQ(out.ve[i], -4.5);
    EXPECT_EQ(out.vd[i], 0.25);
    EXPECT_EQ(out.ins_status[i], in.ins_status[i]);
  }
  // The series written again gives the same bytes.
  EXPECT_EQ(EncodeVn300Binary(out), bytes);
}

TEST(Vn300Stream, OptionalColumnsStayEmptyWhenAbsent) {
  auto r = ReadVn300Stream(EncodeVn300Binary(Flight(5, false, false)));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->ins.size(), 5u);
  EXPECT_TRUE(r->ins.gps_time_s.empty());
  EXPECT_TRUE(r->ins.ins_status.empty());
}

TEST(Vn300Stream, ResynchronisesThroughAsciiGarbageCorruptionAndATruncatedTail) {
  const flight::InsSeries in = Flight(12, true, true);
  const std::string all = EncodeVn300Binary(in);
  const std::size_t packet = all.size() / 12;
  std::string capture = "\x12\x34garbage";    // 9 bytes of noise
  capture += all.substr(1, 10 * packet - 1);  // starts mid-packet: packets 1..9
  capture.insert(capture.size() - 3 * packet,
                 "$VNRRG,27,+006.380,+000.023,-001.953,+1.0640,-0.2531,+3.0614,+00.005,+00.344,"
                 "-09.758,-0.001222,-0.000450,-0.001218*4F\r\n");
  std::string corrupt = all.substr(2 * packet, packet);
  corrupt[20] = static_cast<char>(corrupt[20] ^ 0x40);
  capture += corrupt;  // fails its CRC
  capture += "\xFA";   // a stray sync byte
  capture += "$VNASY,1*XX\r\n";
  capture += all.substr(10 * packet, packet);      // packet 10
  capture += all.substr(11 * packet, packet / 2);  // cut by the end of the capture
  auto r = ReadVn300Stream(capture);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->packets, 10u);  // packets 1..9 and 10
  EXPECT_EQ(r->crc_failures, 1u);
  EXPECT_EQ(r->ascii_lines, 2u);
  EXPECT_EQ(r->truncated_tail, packet / 2);
  EXPECT_EQ(r->first_sync_offset, 9 + static_cast<std::int64_t>(packet) - 1);
  // Noise + the first cut packet + the corrupt packet + the stray sync.
  EXPECT_EQ(r->skipped_bytes, 9 + (packet - 1) + packet + 1);
  ASSERT_EQ(r->ins.size(), 10u);
  EXPECT_NEAR(r->ins.time_s[0], in.time_s[1], 1e-9);
  EXPECT_NEAR(r->ins.time_s[8], in.time_s[9], 1e-9);
  EXPECT_NEAR(r->ins.time_s[9], in.time_s[10], 1e-9);
}

// Issue 17: a packet sent twice is dropped and counted; one that goes back in time is an error
// naming its byte offset.
TEST(Vn300Stream, RepeatedPacketsDroppedAndTimeGoingBackRefused) {
  const flight::InsSeries in = Flight(6, true, true);
  const std::string all = EncodeVn300Binary(in);
  const std::size_t packet = all.size() / 6;
  auto twice = ReadVn300Stream(all.substr(0, 3 * packet) + all.substr(2 * packet));
  ASSERT_TRUE(twice) << twice.error().message;
  EXPECT_EQ(twice->duplicate_packets, 1u);
  EXPECT_EQ(twice->ins.size(), 6u);
  const std::string swapped = all.substr(0, 2 * packet) + all.substr(3 * packet, packet) +
                              all.substr(2 * packet, packet) + all.substr(4 * packet);
  auto back = ReadVn300Stream(swapped);
  ASSERT_FALSE(back);
  EXPECT_EQ(back.error().offset, static_cast<std::int64_t>(3 * packet));
  EXPECT_NE(back.error().message.find("does not follow"), std::string::npos);
}

TEST(Vn300Stream, UsesTimeAttitudeImuAndInsGroupsWhenCommonIsAbsent) {
  Vn300Packet p;
  p.time.time_startup_ns = 2'500'000'000ull;
  p.time.time_gps_ns = 1'000'000'000'000'000'000ull;
  p.attitude.yaw_pitch_roll_deg = Vec3f{10.0f, 1.0f, -2.0f};
  p.imu.angular_rate_rad_s = Vec3f{0.5f, 0.25f, -0.125f};
  p.ins.ins_status = 0x0002;
  p.ins.position_lla = Vec3d{47.5, 8.25, 500.0};
  p.ins.velocity_ned_mps = Vec3f{1.0f, 2.0f, 3.0f};
  Vn300Packet missing = p;
  missing.ins.velocity_ned_mps.reset();
  Vn300Packet later = p;
  later.time.time_startup_ns = 2'505'000'000ull;
  auto r = ReadVn300Stream(Packet(p) + Packet(missing) + Packet(later));
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->packets, 3u);
  EXPECT_EQ(r->incomplete_packets, 1u);
  ASSERT_EQ(r->ins.size(), 2u);
  EXPECT_EQ(r->ins.time_s[0], 2.5);
  EXPECT_EQ(r->ins.gps_time_s[0], 1e9);
  EXPECT_EQ(r->ins.yaw_deg[0], 10.0);
  EXPECT_EQ(r->ins.roll_deg[0], -2.0);
  EXPECT_EQ(r->ins.r_rad_s[0], -0.125);
  EXPECT_EQ(r->ins.lat_deg[0], 47.5);
  EXPECT_EQ(r->ins.alt_m[0], 500.0);
  EXPECT_EQ(r->ins.vd[0], 3.0);
  ASSERT_EQ(r->ins.ins_status.size(), 2u);
  EXPECT_EQ(r->ins.ins_status[0], 2);
}

TEST(Vn300Stream, GpsTimeIsNanWhereAPacketLacksIt) {
  flight::InsSeries in = Flight(3, true, false);
  in.gps_time_s[0] = std::nan("");
  auto r = ReadVn300Stream(EncodeVn300Binary(in));
  ASSERT_TRUE(r);
  ASSERT_EQ(r->ins.gps_time_s.size(), 3u);
  EXPECT_TRUE(std::isnan(r->ins.gps_time_s[0]));
  EXPECT_NEAR(r->ins.gps_time_s[1], in.gps_time_s[1], 1e-6);
}

TEST(Vn300Stream, NoValidPacketIsAnErrorAtTheFirstSync) {
  std::string bytes = "hello \xFA\x01\x09\x00 world";
  auto r = ReadVn300Stream(bytes);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().offset, 6);
  auto none = ReadVn300Stream("no sync at all");
  ASSERT_FALSE(none);
  EXPECT_EQ(none.error().offset, 0);
  // Good packets without the needed fields: still an error, saying why.
  Vn300Packet p;
  p.common.time_startup_ns = 1;
  auto incomplete = ReadVn300Stream(Packet(p));
  ASSERT_FALSE(incomplete);
  EXPECT_NE(incomplete.error().message.find("no VN packet with time"), std::string::npos);
}

}  // namespace
}  // namespace probecal::instruments
