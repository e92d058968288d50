#include <gtest/gtest.h>

#include <cstring>
#include <string_view>
#include <vector>

#include "probecal/core/instruments/vn300.hpp"

namespace probecal::instruments {
namespace {

std::vector<std::uint8_t> Bytes(std::initializer_list<int> list) {
  std::vector<std::uint8_t> out;
  for (int b : list) out.push_back(static_cast<std::uint8_t>(b));
  return out;
}

// REFERENCE 2.6: Common group, TimeStartup + YawPitchRoll, t = 1 s, 90 / -2.5 / 1.25 deg.
const std::vector<std::uint8_t> kWorkedExample =
    Bytes({0xFA, 0x01, 0x09, 0x00, 0x00, 0xCA, 0x9A, 0x3B, 0x00, 0x00, 0x00, 0x00, 0x00,
           0x00, 0xB4, 0x42, 0x00, 0x00, 0x20, 0xC0, 0x00, 0x00, 0xA0, 0x3F, 0x18, 0x43});

TEST(VnCrc16, CheckValueOf123456789) {
  const std::string_view text = "123456789";
  EXPECT_EQ(VnCrc16(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size())),
            0x31C3);
}

TEST(VnCrc16, OverPayloadAndCrcIsZero) {
  EXPECT_EQ(VnCrc16(std::span(kWorkedExample).subspan(1)), 0);
}

TEST(Vn300Packet, EncodesTheWorkedExampleByteForByte) {
  Vn300Packet p;
  p.common.time_startup_ns = 1'000'000'000ull;
  p.common.yaw_pitch_roll_deg = Vec3f{90.0f, -2.5f, 1.25f};
  EXPECT_EQ(EncodeVn300Packet(p), kWorkedExample);
}

TEST(Vn300Packet, DecodesTheWorkedExample) {
  auto p = DecodeVn300Packet(kWorkedExample);
  ASSERT_TRUE(p) << p.error().message;
  ASSERT_TRUE(p->common.time_startup_ns);
  EXPECT_EQ(*p->common.time_startup_ns, 1'000'000'000ull);
  ASSERT_TRUE(p->common.yaw_pitch_roll_deg);
  EXPECT_EQ((*p->common.yaw_pitch_roll_deg)[0], 90.0f);
  EXPECT_EQ((*p->common.yaw_pitch_roll_deg)[1], -2.5f);
  EXPECT_EQ((*p->common.yaw_pitch_roll_deg)[2], 1.25f);
  EXPECT_FALSE(p->common.time_gps_ns);
  EXPECT_FALSE(p->common.position_lla);
  EXPECT_TRUE(p->other.empty());
  auto size = Vn300PacketSize(kWorkedExample);
  ASSERT_TRUE(size);
  EXPECT_EQ(*size, 26u);
}

TEST(Vn300Packet, SizeOfArduPilotPacket1Is170Bytes) {
  // REFERENCE 2.6: groups 0x34 (IMU, Attitude, INS), masks 0x072E / 0x0106 / 0x0612.
  std::vector<std::uint8_t> header = Bytes({0xFA, 0x34, 0x2E, 0x07, 0x06, 0x01, 0x12, 0x06});
  header.resize(170, 0);
  auto size = Vn300PacketSize(header);
  ASSERT_TRUE(size) << size.error().message;
  EXPECT_EQ(*size, 170u);
}

Vn300Packet RichPacket() {
  Vn300Packet p;
  p.common.time_startup_ns = 123456789012ull;
  p.common.time_gps_ns = 1'400'000'000'000'000'000ull;
  p.common.quaternion = std::array<float, 4>{0.1f, -0.2f, 0.3f, 0.927f};
  p.common.mag_pres = VnMagPres{{0.2f, -0.1f, 0.45f}, 21.5f, 95.204f};
  p.common.ins_status = 0x0206;
  p.time.gps_week = 2215;
  p.time.time_utc = VnTimeUtc{26, 6, 1, 12, 0, 0, 50};
  p.time.time_status = 7;
  p.imu.angular_rate_rad_s = Vec3f{0.01f, 0.02f, -0.03f};
  p.gnss1.fix = 3;
  p.gnss1.num_sats = 14;
  p.gnss1.position_lla = Vec3d{60.8923753, 68.6848852, 41.374};
  p.attitude.ypr_uncertainty_deg = Vec3f{0.5f, 0.1f, 0.1f};
  p.ins.velocity_ned_mps = Vec3f{12.5f, -3.25f, 0.5f};
  p.ins.position_uncertainty_m = 1.6f;
  // Fields without a typed member: Attitude DCM (36 bytes), GNSS2 SatInfo with 2 satellites
  // (2 + 8 * 2 bytes) and GNSS1 RawMeas with 1 measurement (12 + 28 bytes, extension word).
  VnRawField dcm{kVnAttitude, 3, std::vector<std::uint8_t>(36)};
  for (std::size_t i = 0; i < dcm.bytes.size(); ++i) dcm.bytes[i] = static_cast<std::uint8_t>(i);
  VnRawField sat_info{kVnGnss2, 14, std::vector<std::uint8_t>(18, 0xAB)};
  sat_info.bytes[0] = 2;
  VnRawField raw_meas{kVnGnss1, 16, std::vector<std::uint8_t>(40, 0x5A)};
  raw_meas.bytes[10] = 1;
  p.other = {raw_meas, dcm, sat_info};  // ascending (group, field)
  return p;
}

TEST(Vn300Packet, RoundTripsEveryGroupIncludingVariableAndExtensionFields) {
  const Vn300Packet p = RichPacket();
  const std::vector<std::uint8_t> bytes = EncodeVn300Packet(p);
  // Group byte: Common, Time, IMU, GNSS1, Attitude, INS, GNSS2 = 0x7F.
  EXPECT_EQ(bytes[1], 0x7F);
  // GNSS1 type word carries the extension bit (RawMeas is bit 16 = extension word bit 0).
  auto decoded = DecodeVn300Packet(bytes);
  ASSERT_TRUE(decoded) << decoded.error().message;
  EXPECT_EQ(decoded->common.time_startup_ns, p.common.time_startup_ns);
  EXPECT_EQ(decoded->common.time_gps_ns, p.common.time_gps_ns);
  EXPECT_EQ(decoded->common.quaternion, p.common.quaternion);
  EXPECT_EQ(decoded->common.mag_pres, p.common.mag_pres);
  EXPECT_EQ(decoded->common.ins_status, p.common.ins_status);
  EXPECT_EQ(decoded->time.gps_week, p.time.gps_week);
  EXPECT_EQ(decoded->time.time_utc, p.time.time_utc);
  EXPECT_EQ(decoded->time.time_status, p.time.time_status);
  EXPECT_EQ(decoded->imu.angular_rate_rad_s, p.imu.angular_rate_rad_s);
  EXPECT_EQ(decoded->gnss1.fix, p.gnss1.fix);
  EXPECT_EQ(decoded->gnss1.num_sats, p.gnss1.num_sats);
  EXPECT_EQ(decoded->gnss1.position_lla, p.gnss1.position_lla);
  EXPECT_EQ(decoded->attitude.ypr_uncertainty_deg, p.attitude.ypr_uncertainty_deg);
  EXPECT_EQ(decoded->ins.velocity_ned_mps, p.ins.velocity_ned_mps);
  EXPECT_EQ(decoded->ins.position_uncertainty_m, p.ins.position_uncertainty_m);
  EXPECT_EQ(decoded->other, p.other);
  EXPECT_EQ(EncodeVn300Packet(*decoded), bytes);
  // Size by hand: 1 sync + 1 group byte + 8 type words (GNSS1 has two) x 2 + payload + 2 CRC.
  const std::size_t payload =
      (8 + 8 + 16 + 20 + 2) + (2 + 8 + 1) + 12 + (1 + 1 + 24 + 40) + (36 + 12) + (12 + 4) + 18;
  EXPECT_EQ(bytes.size(), 1 + 1 + 16 + payload + 2);
}

TEST(Vn300Packet, RejectsUnknownFieldBits) {
  // Common type word with bit 14 (TimeGpsPps, known) and extension word bit 0 (field 16: none).
  std::vector<std::uint8_t> bytes = Bytes({0xFA, 0x01, 0x00, 0xC0, 0x01, 0x00});
  bytes.resize(40, 0);
  auto p = Vn300PacketSize(bytes);
  ASSERT_FALSE(p);
  EXPECT_EQ(p.error().code, ErrorCode::kUnsupported);
  EXPECT_EQ(p.error().offset, 2);
  EXPECT_NE(p.error().message.find("unknown field bit 16"), std::string::npos);
  // Time group bit 10 is beyond its table.
  auto t = Vn300PacketSize(Bytes({0xFA, 0x02, 0x00, 0x04, 0, 0, 0, 0}));
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message.find("unknown field bit 10 in group 2"), std::string::npos);
}

TEST(Vn300Packet, RejectsGroupsBeyondTheTablesAndEmptyMasks) {
  auto ext = Vn300PacketSize(Bytes({0xFA, 0x81, 0x10, 0x01, 0x00, 0, 0, 0, 0, 0, 0, 0, 0}));
  ASSERT_FALSE(ext);
  EXPECT_EQ(ext.error().offset, 2);
  auto none = Vn300PacketSize(Bytes({0xFA, 0x00, 0x00, 0x00}));
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find("no output group"), std::string::npos);
  auto empty_word = Vn300PacketSize(Bytes({0xFA, 0x01, 0x00, 0x00, 0x00, 0x00}));
  ASSERT_FALSE(empty_word);
  EXPECT_NE(empty_word.error().message.find("selects no field"), std::string::npos);
}

TEST(Vn300Packet, ReportsCrcMismatchTruncationAndTrailingBytes) {
  std::vector<std::uint8_t> bad = kWorkedExample;
  bad[10] ^= 0x01;
  auto crc = DecodeVn300Packet(bad);
  ASSERT_FALSE(crc);
  EXPECT_EQ(crc.error().offset, 24);
  EXPECT_NE(crc.error().message.find("CRC mismatch"), std::string::npos);
  auto cut = DecodeVn300Packet(std::span(kWorkedExample).first(20));
  ASSERT_FALSE(cut);
  EXPECT_EQ(cut.error().offset, 20);
  std::vector<std::uint8_t> longer = kWorkedExample;
  longer.push_back(0);
  auto extra = DecodeVn300Packet(longer);
  ASSERT_FALSE(extra);
  EXPECT_EQ(extra.error().offset, 26);
  auto nosync = DecodeVn300Packet(std::span(kWorkedExample).subspan(1));
  ASSERT_FALSE(nosync);
  EXPECT_EQ(nosync.error().offset, 0);
}

TEST(Vn300Packet, VariableFieldCountDrivesTheSize) {
  Vn300Packet p;
  p.common.time_startup_ns = 5;
  p.other = {VnRawField{kVnGnss1, 14, std::vector<std::uint8_t>(2 + 8 * 3, 0)}};
  p.other[0].bytes[0] = 3;
  const auto bytes = EncodeVn300Packet(p);
  EXPECT_EQ(bytes.size(), 1u + 1 + 2 + 2 + 8 + 26 + 2);
  auto size = Vn300PacketSize(bytes);
  ASSERT_TRUE(size);
  EXPECT_EQ(*size, bytes.size());
  // A raw field whose size disagrees with its count byte is left out.
  p.other[0].bytes[0] = 4;
  EXPECT_EQ(EncodeVn300Packet(p).size(), 1u + 1 + 2 + 8 + 2);
}

}  // namespace
}  // namespace probecal::instruments
