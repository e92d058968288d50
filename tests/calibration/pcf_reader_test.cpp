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
  // Fewer rows than promised: reported on the count's line, before anything is allocated from
  // it (issue 17: CalPts=2000000000 in a 61 kB file).
  ExpectError(Header(2, 1) + kColumns + kRow, 3, "CalPts 2: the header promises 3 rows");
  ExpectError(Header(0, 2000000000) + kColumns + kRow, 4, "TstPts 2000000000");
  // Brackets contradicting the Units= line (issue 17).
  ExpectError("FileType=PCF\nNHL=7\nCalPts=1\nTstPts=0\nNP=5\nUnits=Pa C\n" + kColumns + kRow, 7,
              "contradicts Units=Pa (line 6)");
  // Missing column.
  ExpectError(Header(1, 0) + "Theta[deg]\tPhi[deg]\tP1[Torr]\n" + kRow, 6, "expected 10 columns");
  // Unknown unit.
  std::string furlong = kColumns;
  furlong.replace(furlong.find("P3[Torr]"), 8, "P3[furlong]");
  ExpectError(Header(1, 0) + furlong + kRow, 6, "furlong");
  // Not the PCF layout.
  ExpectError(Header(1, 0) +
                  "Cone[deg]\tPhi[deg]\tP1[Torr]\tP2[Torr]\tP3[Torr]\tP4[Torr]\t"
                  "P5[Torr]\tPt[Torr]\tPs[Abs,Torr]\tTs[C]\n" +
                  kRow,
              6, "starts with Theta");
  // Bad header count.
  ExpectError("FileType=PCF\nCalPts=abc\n", 2, "CalPts");
  ExpectError("FileType=PCF\nNHL=9\nCalPts=0\nTstPts=0\nNP=5\n" + kColumns, 2, "NHL=9");
}

// The Makani encoding of the same format (REFERENCE 4.1): CRLF, header lines padded with tabs,
// no trailing tab on rows, quoted and renamed static/temperature columns, and one real file's
// corrupted first line. It must read to exactly the same points.
TEST(PcfReader, MakaniEncodingReadsTheSame) {
  const std::string nasa = ReadFileBytes(kFile).value();
  std::string makani;
  std::size_t start = 0;
  int line = 0;
  while (start < nasa.size()) {
    const std::size_t end = nasa.find('\n', start);
    std::string text = nasa.substr(start, end - start);
    start = end == std::string::npos ? nasa.size() : end + 1;
    ++line;
    if (line == 1) {
      text = "rr";
    } else if (line <= 13) {
      text += "\t\t\t\t";
    } else {
      while (!text.empty() && text.back() == '\t') text.pop_back();
      if (line == 14) {
        text.replace(text.find("Ps[Abs,Torr]"), 12, "\"Po[Abs,Torr]\"");
        text.replace(text.find("Ts[C]"), 5, "To[C]");
      }
    }
    makani += text + "\r\n";
  }
  auto a = ParsePcf(nasa, "nasa.csv");
  auto b = ParsePcf(makani, "makani.pcf");
  ASSERT_TRUE(a) << a.error().ToString();
  ASSERT_TRUE(b) << b.error().ToString();
  ASSERT_EQ(b->calibration.size(), 490U);
  ASSERT_EQ(b->validation.size(), 95U);
  EXPECT_EQ(b->serial, "16328-1");
  ASSERT_EQ(b->warnings.size(), 1U);
  EXPECT_NE(b->warnings[0].find("makani.pcf:1:"), std::string::npos);
  for (std::size_t i = 0; i < 490; ++i) {
    EXPECT_EQ(a->calibration[i].port_pa, b->calibration[i].port_pa);
    EXPECT_EQ(a->calibration[i].static_abs_pa, b->calibration[i].static_abs_pa);
    EXPECT_EQ(a->calibration[i].temperature_k, b->calibration[i].temperature_k);
  }
}

TEST(PcfReader, MissingFileNamesThePath) {
  auto f = ReadPcfFile("/nonexistent/probe.pcf");
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().file, "/nonexistent/probe.pcf");
  EXPECT_EQ(f.error().code, ErrorCode::kIo);
}

}  // namespace
}  // namespace probecal::calibration
