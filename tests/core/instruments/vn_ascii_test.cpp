#include <gtest/gtest.h>

#include <cstdio>
#include <span>
#include <string>

#include "probecal/core/instruments/vn300.hpp"
#include "probecal/core/instruments/vn_ascii.hpp"

namespace probecal::instruments {
namespace {

// REFERENCE 2.4, checksums re-verified there (0x5F and 0x4F).
constexpr const char* kIns =
    "$VNRRG,63,333811.902862,1694,0004,+009.500,-004.754,-000.225,+32.95602815,-096.71424297,"
    "+00171.195,-000.840,-000.396,-000.109,07.8,01.6,0.23*5F\r\n";
constexpr const char* kYmr =
    "$VNRRG,27,+006.380,+000.023,-001.953,+1.0640,-0.2531,+3.0614,+00.005,+00.344,-09.758,"
    "-0.001222,-0.000450,-0.001218*4F";

TEST(VnAscii, ParsesTheManualInsExample) {
  auto line = ParseVnAsciiLine(kIns);
  ASSERT_TRUE(line) << line.error().message;
  EXPECT_EQ(line->header, "VNRRG");
  EXPECT_EQ(line->register_id, 63);
  EXPECT_EQ(line->checksum, VnChecksum::kXor8);
  ASSERT_TRUE(line->ins);
  EXPECT_DOUBLE_EQ(line->ins->gps_tow_s, 333811.902862);
  EXPECT_EQ(line->ins->gps_week, 1694);
  EXPECT_EQ(line->ins->ins_status, 0x0004);  // GNSS fix OK, mode 0
  EXPECT_DOUBLE_EQ(line->ins->yaw_pitch_roll_deg[0], 9.5);
  EXPECT_DOUBLE_EQ(line->ins->yaw_pitch_roll_deg[1], -4.754);
  EXPECT_DOUBLE_EQ(line->ins->lat_deg, 32.95602815);
  EXPECT_DOUBLE_EQ(line->ins->lon_deg, -96.71424297);
  EXPECT_DOUBLE_EQ(line->ins->alt_m, 171.195);
  EXPECT_DOUBLE_EQ(line->ins->velocity_ned_mps[2], -0.109);
  EXPECT_DOUBLE_EQ(line->ins->velocity_uncertainty_mps, 0.23);
}

TEST(VnAscii, ParsesTheManualYmrExample) {
  auto line = ParseVnAsciiLine(kYmr);
  ASSERT_TRUE(line) << line.error().message;
  ASSERT_TRUE(line->ymr);
  EXPECT_DOUBLE_EQ(line->ymr->yaw_pitch_roll_deg[0], 6.38);
  EXPECT_DOUBLE_EQ(line->ymr->mag_gauss[2], 3.0614);
  EXPECT_DOUBLE_EQ(line->ymr->accel_mps2[2], -9.758);
  EXPECT_DOUBLE_EQ(line->ymr->gyro_rad_s[0], -0.001222);
}

TEST(VnAscii, XorChecksumsOfTheExamples) {
  const std::string ins(kIns);
  EXPECT_EQ(VnXorChecksum(ins.substr(1, ins.find('*') - 1)), 0x5F);
  const std::string ymr(kYmr);
  EXPECT_EQ(VnXorChecksum(ymr.substr(1, ymr.find('*') - 1)), 0x4F);
}

TEST(VnAscii, AcceptsTheFourDigitCrcAndTheUncheckedForm) {
  const std::string body =
      "VNYMR,+006.380,+000.023,-001.953,+1.0640,-0.2531,+3.0614,+00.005,+00.344,-09.758,"
      "-0.001222,-0.000450,-0.001218";
  const auto crc =
      VnCrc16(std::span(reinterpret_cast<const std::uint8_t*>(body.data()), body.size()));
  char sum[8];
  std::snprintf(sum, sizeof sum, "%04X", crc);
  auto line = ParseVnAsciiLine("$" + body + "*" + sum + "\r\n");
  ASSERT_TRUE(line) << line.error().message;
  EXPECT_EQ(line->checksum, VnChecksum::kCrc16);
  EXPECT_EQ(line->header, "VNYMR");
  ASSERT_TRUE(line->ymr);
  EXPECT_DOUBLE_EQ(line->ymr->yaw_pitch_roll_deg[2], -1.953);
  auto unchecked = ParseVnAsciiLine("$VNASY,0*XX");
  ASSERT_TRUE(unchecked);
  EXPECT_EQ(unchecked->checksum, VnChecksum::kNotChecked);
  EXPECT_EQ(unchecked->fields, std::vector<std::string>{"0"});
}

TEST(VnAscii, RejectsWrongChecksumsAndMalformedLines) {
  std::string ins(kIns);
  ins[ins.find('*') + 2] = '0';  // *50
  auto wrong = ParseVnAsciiLine(ins);
  ASSERT_FALSE(wrong);
  EXPECT_NE(wrong.error().message.find("computed 5F"), std::string::npos);
  // ArduPilot's comment checksum (REFERENCE 2.4 pitfall) is wrong.
  EXPECT_FALSE(ParseVnAsciiLine("$VNRRG,75,1,16,15,0001,000C,0014*0C"));
  EXPECT_FALSE(ParseVnAsciiLine("VNRRG,63*00"));
  EXPECT_FALSE(ParseVnAsciiLine("$VNRRG,63"));
  EXPECT_FALSE(ParseVnAsciiLine("$VNRRG,63*5"));
  auto count = ParseVnAsciiLine("$VNINS,1,2*" + [] {
    char s[4];
    std::snprintf(s, sizeof s, "%02X", VnXorChecksum("VNINS,1,2"));
    return std::string(s);
  }());
  ASSERT_FALSE(count);
  EXPECT_NE(count.error().message.find("expected 15 fields"), std::string::npos);
}

}  // namespace
}  // namespace probecal::instruments
