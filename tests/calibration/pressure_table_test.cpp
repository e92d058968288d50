// Pressure tables for `probecal apply`: units to SI, pass-through columns, and one clear error
// with file and line for every kind of bad input.
#include "probecal/calibration/pressure_table.hpp"

#include <gtest/gtest.h>

#include "probecal/core/units.hpp"

namespace probecal::calibration {
namespace {

TEST(PressureTable, ParsesUnitsAndPassThrough) {
  const std::string csv =
      "# five-hole probe, transducers referenced to the Pitot static\n"
      "time[s],P1[Torr],P2[Pa],P3[hPa],P4[kPa],P5[inH2O],Pref[mbar],T[C],RH[%],note\n"
      "0.01,1,2,3,4,5,1000,15,40,\"a, b\"\n"
      "0.02,1.5,2.5,3.5,4.5,5.5,1001,16,41,c\n";
  auto t = ParsePressureTable(csv, "p.csv");
  ASSERT_TRUE(t) << t.error().ToString();
  EXPECT_EQ(t->rows, 2U);
  EXPECT_NEAR(t->hole_pa[0][0], units::kPascalPerTorr, 1e-12);
  EXPECT_DOUBLE_EQ(t->hole_pa[1][0], 2.0);
  EXPECT_DOUBLE_EQ(t->hole_pa[2][0], 300.0);
  EXPECT_DOUBLE_EQ(t->hole_pa[3][1], 4500.0);
  EXPECT_NEAR(t->hole_pa[4][0], 5 * units::kPascalPerInH2O, 1e-9);
  EXPECT_DOUBLE_EQ(t->reference_abs_pa[1], 100100.0);
  EXPECT_DOUBLE_EQ(t->temperature_k[0], 288.15);
  EXPECT_DOUBLE_EQ(t->relative_humidity[1], 41.0);
  ASSERT_EQ(t->passthrough_headers.size(), 2U);
  EXPECT_EQ(t->passthrough_headers[0], "time[s]");
  EXPECT_EQ(t->passthrough[1][0], "a, b");

  PortMap ports;  // centre 1, right 2, left 3, down 4, up 5
  ports.centre = 3;
  ports.left = 1;
  const PressureSeries s = SeriesFor(*t, ports);
  EXPECT_DOUBLE_EQ(s.centre[0], 300.0);
  EXPECT_NEAR(s.left[0], units::kPascalPerTorr, 1e-12);
}

TEST(PressureTable, TabSeparatedWithoutOptionalColumns) {
  auto t = ParsePressureTable("P1[Pa]\tP2[Pa]\tP3[Pa]\tP4[Pa]\tP5[Pa]\n1\t2\t3\t4\t5\n", "t.tsv");
  ASSERT_TRUE(t) << t.error().ToString();
  EXPECT_TRUE(t->reference_abs_pa.empty());
  EXPECT_TRUE(t->temperature_k.empty());
  EXPECT_DOUBLE_EQ(t->hole_pa[4][0], 5.0);
}

void ExpectError(const std::string& csv, std::int64_t line, const std::string& fragment) {
  auto t = ParsePressureTable(csv, "in.csv");
  ASSERT_FALSE(t) << csv;
  EXPECT_EQ(t.error().file, "in.csv");
  EXPECT_EQ(t.error().line, line) << t.error().ToString();
  EXPECT_NE(t.error().ToString().find(fragment), std::string::npos) << t.error().ToString();
}

TEST(PressureTable, Errors) {
  const std::string head = "P1[Pa],P2[Pa],P3[Pa],P4[Pa],P5[Pa]\n";
  ExpectError("", 0, "empty file");
  ExpectError("# only a comment\n", 0, "empty file");
  ExpectError(head, 1, "no data rows");
  ExpectError("P1[Pa],P2[Pa],P3[Pa],P5[Pa]\n1,2,3,4\n", 1, "missing column P4");
  ExpectError("P1[Pa],P2[Pa],P3[Pa],P4[Pa],P5\n1,2,3,4,5\n", 1, "needs a pressure unit");
  ExpectError("P1[Pa],P2[Pa],P3[Pa],P4[Pa],P5[bogus]\n1,2,3,4,5\n", 1, "bogus");
  ExpectError("P1[Pa],P2[Pa],P3[Pa],P4[Pa],P5[Pa],T[F]\n1,2,3,4,5,6\n", 1, "temperature unit");
  ExpectError("P1[Pa],P1[Pa],P3[Pa],P4[Pa],P5[Pa]\n1,2,3,4,5\n", 1, "appears twice");
  ExpectError(head + "1,2,3,4,5\n1,2,3\n", 3, "truncated");
  ExpectError(head + "1,2,3,4,5\n1,2,x,4,5\n", 3, "'x' is not a finite number");
  ExpectError(head + "1,2,3,4,5\n1,2,,4,5\n", 3, "P3[Pa]");
  ExpectError(head + "1,2,3,4,5,6\n", 2, "expected 5 fields, found 6");
  const std::string with_ambient = "P1[Pa],P2[Pa],P3[Pa],P4[Pa],P5[Pa],Pref[hPa],T[C]\n";
  ExpectError(with_ambient + "1,2,3,4,5,1013,15\n1,2,3,4,5,0,15\n", 3, "must be > 0");
  ExpectError(with_ambient + "1,2,3,4,5,1013,-300\n", 2, "below absolute zero");
  // Issue 17: a first line of megabytes is refused from its first 64 KiB; a header line after a
  // comment is refused by its own length.
  ExpectError(std::string(200000, 'x'), 1, "longer than 65536 bytes: not a header line");
  ExpectError("# a comment\n" + std::string(70000, 'P') + "\n1\n", 2, "not a header line");
  EXPECT_FALSE(CheckFirstLineLength(std::string(70000, 'x'), "t.csv").has_value());
  EXPECT_TRUE(CheckFirstLineLength(head + std::string(70000, 'x'), "t.csv").has_value());
}

TEST(PressureTable, OutputColumnsAndNumbers) {
  auto t = ParsePressureTable("id,P1[Pa],P2[Pa],P3[Pa],P4[Pa],P5[Pa]\nA,1,2,3,4,5\n", "x.csv");
  ASSERT_TRUE(t);
  FlowSolution f;
  f.Resize(1);
  f.alpha_deg[0] = 0.1;
  f.flags[0] = kFlagLowDenominator;
  const std::string out = FormatFlowTable(*t, f);
  EXPECT_EQ(out.substr(0, out.find('\n')),
            "id,alpha[deg],beta[deg],q[Pa],Ps[Pa],P0[Pa],U[m/s],u[m/s],v[m/s],w[m/s],flags");
  EXPECT_NE(out.find("A,0.1,nan,"), std::string::npos) << out;
  EXPECT_EQ(out.back(), '\n');
  EXPECT_EQ(FormatNumber(0.1 + 0.2), "0.30000000000000004");
}

}  // namespace
}  // namespace probecal::calibration
