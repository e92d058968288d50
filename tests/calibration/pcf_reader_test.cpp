// Aeroprobe PCF reader: a real file decodes to the values it holds; malformed bytes give one
// error that names the file and line.
#include "probecal/calibration/pcf_reader.hpp"

#include <gtest/gtest.h>

#include <string>

#include "probecal/core/file_io.hpp"
#include "probecal/core/units.hpp"

namespace probecal::calibration {
namespace {

const std::string kFile = std::string(PROBECAL_TEST_DATA_DIR) +
                          "/calibration/aeroprobe-nasa-16328/16328-1/16328-1_M100.csv";

TEST(PcfReader, RealFileHoldsItsPoints) {
  auto f = ReadPcfFile(kFile);
  ASSERT_TRUE(f) << f.error().ToString();
  EXPECT_EQ(f->serial, "16328-1");
  EXPECT_EQ(f->facility, "APL");
  EXPECT_EQ(f->port_numbering, "AP Standard");
  EXPECT_EQ(f->ports, 6);
  EXPECT_DOUBLE_EQ(f->mach_nominal, 0.1);
  ASSERT_EQ(f->calibration.size(), 490U);
  ASSERT_EQ(f->validation.size(), 95U);
  // First data row (line 15): 0.000 0.000 4.96966 2.66950 2.53542 2.55914 2.64746 0.03834
  // 4.96702 711.54199 14.80
  const PcfPoint& p = f->calibration.front();
  EXPECT_EQ(p.line, 15);
  EXPECT_DOUBLE_EQ(p.cone_deg, 0.0);
  EXPECT_NEAR(p.port_pa[0], 4.96966 * units::kPascalPerTorr, 1e-9);
  EXPECT_NEAR(p.port_pa[4], 2.64746 * units::kPascalPerTorr, 1e-9);
  EXPECT_NEAR(p.port_pa[5], 0.03834 * units::kPascalPerTorr, 1e-9);
  EXPECT_NEAR(p.total_pa, 4.96702 * units::kPascalPerTorr, 1e-9);
  EXPECT_NEAR(p.static_abs_pa, 711.54199 * units::kPascalPerTorr, 1e-9);
  EXPECT_NEAR(p.temperature_k, 287.95, 1e-9);
  // First validation point (line 505): cone 0.141, roll 45.
  EXPECT_EQ(f->validation.front().line, 505);
  EXPECT_DOUBLE_EQ(f->validation.front().cone_deg, 0.141);
  EXPECT_DOUBLE_EQ(f->validation.front().roll_deg, 45.0);
}

std::string Header(int cal, int tst) {
  return "FileType=PCF\nNHL=6\nCalPts=" + std::to_string(cal) + "\nTstPts=" + std::to_string(tst) +
         "\nNP=5\n";
}
const std::string kColumns =
    "Theta[deg]\tPhi[deg]\tP1[Torr]\tP2[Torr]\tP3[Torr]\tP4[Torr]\tP5[Torr]\tPt[Torr]\t"
    "Ps[Abs,Torr]\tTs[C]\t\n";
const std::string kRow = "1.0\t2.0\t5.0\t2.6\t2.5\t2.5\t2.6\t5.0\t711.5\t14.8\t\n";

TEST(PcfReader, SmallValidFile) {
  // NHL counts the header lines including the column line: 5 Key=Value lines + 1 = 6.
  auto f = ParsePcf(Header(1, 1) + kColumns + kRow + kRow, "x.pcf");
  ASSERT_TRUE(f) << f.error().ToString();
  EXPECT_EQ(f->calibration.size(), 1U);
  EXPECT_EQ(f->validation.size(), 1U);
  EXPECT_NEAR(f->validation[0].static_abs_pa, 711.5 * units::kPascalPerTorr, 1e-9);
}

void ExpectError(const std::string& bytes, std::int64_t line, const std::string& fragment) {
  auto f = ParsePcf(bytes, "probe.pcf");
  ASSERT_FALSE(f) << "accepted: " << bytes;
  EXPECT_EQ(f.error().file, "probe.pcf");
  EXPECT_EQ(f.error().line, line) << f.error().ToString();
  EXPECT_NE(f.error().ToString().find(fragment), std::string::npos) << f.error().ToString();
  EXPECT_EQ(f.error().code, ErrorCode::kParse);
}

TEST(PcfReader, Errors) {
  ExpectError("", 0, "empty file");
  ExpectError("FileType=CSV\n", 1, "not a PCF file");
  // Truncated row on line 8.
  ExpectError(Header(2, 0) + kColumns + kRow + "1.0\t2.0\t5.0\n", 8, "truncated");
  // Non-numeric field on line 7.
  ExpectError(Header(1, 0) + kColumns + "1.0\tx\t5.0\t2.6\t2.5\t2.5\t2.6\t5.0\t711.5\t14.8\n", 7,
              "'x' is not a finite number");
  // Fewer rows than promised: reported on the last line.
  ExpectError(Header(2, 1) + kColumns + kRow, 7, "promises 3 rows");
  // Missing column.
  ExpectError(Header(1, 0) + "Theta[deg]\tPhi[deg]\tP1[Torr]\n" + kRow, 6, "missing column");
  // Unknown unit.
  ExpectError(Header(1, 0) + "Theta[deg]\tPhi[deg]\tP1[furlong]\n" + kRow, 6, "furlong");
  // Bad header count.
  ExpectError("FileType=PCF\nCalPts=abc\n", 2, "CalPts");
  ExpectError("FileType=PCF\nNHL=9\nCalPts=0\nTstPts=0\nNP=5\n" + kColumns, 6, "NHL=9");
}

TEST(PcfReader, MissingFileNamesThePath) {
  auto f = ReadPcfFile("/nonexistent/probe.pcf");
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().file, "/nonexistent/probe.pcf");
  EXPECT_EQ(f.error().code, ErrorCode::kIo);
}

}  // namespace
}  // namespace probecal::calibration
