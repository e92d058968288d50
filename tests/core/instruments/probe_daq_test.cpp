#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "probecal/core/instruments/probe_daq.hpp"

namespace probecal::instruments {
namespace {

constexpr const char* kPaFile =
    "# probecal.probe-daq v1\n"
    "# device: DAQ-5H rev B\n"
    "# serial: 0042\n"
    "# sample_rate_hz: 1000\n"
    "# units: Pa\n"
    "# operator: kirk\n"
    "time_s,p1_pa,p2_pa,p3_pa,p4_pa,p5_pa,p_ref_abs_pa\n"
    "0.000000,612.500,-10.250,20.125,-5.000,7.750,95204.000\n"
    "0.001000,613.000,-10.000,20.000,-5.125,7.500,95204.500\n";

TEST(ProbeDaq, ReadsPascalFileWithMetadataAndHoleMapping) {
  auto file = ReadProbeDaqFile(kPaFile);
  ASSERT_TRUE(file) << file.error().ToString();
  EXPECT_EQ(file->units, "Pa");
  EXPECT_EQ(file->device, "DAQ-5H rev B");
  EXPECT_EQ(file->serial, "0042");
  ASSERT_TRUE(file->sample_rate_hz);
  EXPECT_EQ(*file->sample_rate_hz, 1000.0);
  ASSERT_EQ(file->metadata.size(), 5u);
  EXPECT_EQ(file->metadata[4].first, "operator");
  const flight::ProbeDaqSeries& s = file->series;
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s.time_s[1], 0.001);
  EXPECT_EQ(s.centre[0], 612.5);  // P1
  EXPECT_EQ(s.right[0], -10.25);  // P2
  EXPECT_EQ(s.left[0], 20.125);   // P3
  EXPECT_EQ(s.down[0], -5.0);     // P4
  EXPECT_EQ(s.up[0], 7.75);       // P5
  ASSERT_EQ(s.reference_pa.size(), 2u);
  EXPECT_EQ(s.reference_pa[1], 95204.5);
}

TEST(ProbeDaq, ColumnsInAnyOrderAndCrLf) {
  auto s = ReadProbeDaqCsv(
      "# probecal.probe-daq v1\r\np5_pa,p4_pa,p3_pa,p2_pa,p1_pa,time_s\r\n 5 , 4,3,2,+1,0.5\r\n");
  ASSERT_TRUE(s) << s.error().ToString();
  ASSERT_EQ(s->size(), 1u);
  EXPECT_EQ(s->centre[0], 1.0);
  EXPECT_EQ(s->up[0], 5.0);
  EXPECT_EQ(s->time_s[0], 0.5);
  EXPECT_TRUE(s->reference_pa.empty());
}

TEST(ProbeDaq, VoltsThroughTheTransducerMap) {
  const std::string file =
      "# probecal.probe-daq v1\n# units: V\ntime_s,p1_v,p2_v,p3_v,p4_v,p5_v\n"
      "10.0,2.5,1.0,0.5,0.25,3.0\n";
  auto without = ReadProbeDaqCsv(file);
  ASSERT_FALSE(without);
  EXPECT_EQ(without.error().line, 3);
  EXPECT_NE(without.error().message.find("transducer map"), std::string::npos);
  TransducerMap map;
  for (std::size_t i = 0; i < 5; ++i) map.holes[i] = {1000.0 * static_cast<double>(i + 1), 0.5};
  auto s = ReadProbeDaqCsv(file, ProbeDaqReadOptions{map});
  ASSERT_TRUE(s) << s.error().ToString();
  EXPECT_DOUBLE_EQ(s->centre[0], (2.5 - 0.5) * 1000.0);
  EXPECT_DOUBLE_EQ(s->right[0], (1.0 - 0.5) * 2000.0);
  EXPECT_DOUBLE_EQ(s->left[0], 0.0);
  EXPECT_DOUBLE_EQ(s->down[0], (0.25 - 0.5) * 4000.0);
  EXPECT_DOUBLE_EQ(s->up[0], (3.0 - 0.5) * 5000.0);
  map.holes[2].pa_per_volt = 0.0;
  EXPECT_FALSE(map.Validate());
  EXPECT_FALSE(ReadProbeDaqCsv(file, ProbeDaqReadOptions{map}));
}

struct BadCase {
  const char* name;
  std::string body;  // after the magic line
  std::int64_t line;
  const char* message;
};

TEST(ProbeDaq, ErrorsNameTheLine) {
  const std::string h = "time_s,p1_pa,p2_pa,p3_pa,p4_pa,p5_pa\n";
  const BadCase cases[] = {
      {"missing column", "time_s,p1_pa,p2_pa,p3_pa,p4_pa\n0,1,2,3,4\n", 2,
       "missing column 'p5_pa'"},
      {"unknown column", "time_s,p1_pa,p2_pa,p3_pa,p4_pa,p5_pa,p6_pa\n", 2, "unknown column 7"},
      {"duplicate", "time_s,p1_pa,p1_pa,p3_pa,p4_pa,p5_pa\n", 2, "duplicate column"},
      {"mixed units", "time_s,p1_pa,p2_v,p3_pa,p4_pa,p5_pa\n", 2, "mix Pa and V"},
      {"declared units", "# units: V\n" + h, 3, "'# units: V' but the columns are in Pa"},
      {"bad units", "# units: psi\n" + h, 3, "units must be Pa or V"},
      {"bad rate", "# sample_rate_hz: fast\n" + h, 3, "sample_rate_hz"},
      {"non-numeric", h + "0,1,2,3,4,5\n0.001,1,2,x3,4,5\n", 4,
       "column 4 (p3_pa): not a number: 'x3'"},
      {"short row", h + "0,1,2,3,4\n", 3, "expected 6 columns, found 5"},
      {"long row", h + "0,1,2,3,4,5,6\n", 3, "more than 6 columns"},
      {"trailing comma", h + "0,1,2,3,4,5,\n", 3, "more than 6 columns"},
      {"empty field", h + "0,1,,3,4,5\n", 3, "column 3 (p2_pa): not a number: ''"},
      {"time equal", h + "0,1,2,3,4,5\n0,1,2,3,4,5\n", 4, "time_s does not increase"},
      {"time back", h + "1,1,2,3,4,5\n2,1,2,3,4,5\n1.5,1,2,3,4,5\n", 5, "does not increase"},
      {"time nan", h + "nan,1,2,3,4,5\n", 3, "not finite"},
      {"no header", "# only comments\n", 3, "no header"},
  };
  for (const BadCase& c : cases) {
    auto r = ReadProbeDaqCsv("# probecal.probe-daq v1\n" + c.body);
    ASSERT_FALSE(r) << c.name;
    EXPECT_EQ(r.error().line, c.line) << c.name << ": " << r.error().message;
    EXPECT_NE(r.error().message.find(c.message), std::string::npos)
        << c.name << ": " << r.error().message;
  }
  auto magic = ReadProbeDaqCsv("time_s,p1_pa\n");
  ASSERT_FALSE(magic);
  EXPECT_EQ(magic.error().line, 1);
  EXPECT_NE(magic.error().message.find("# probecal.probe-daq v1"), std::string::npos);
}

TEST(ProbeDaq, NanPressureIsAMissingSample) {
  auto s = ReadProbeDaqCsv(
      "# probecal.probe-daq v1\ntime_s,p1_pa,p2_pa,p3_pa,p4_pa,p5_pa\n"
      "0,nan,2,3,4,5\n");
  ASSERT_TRUE(s);
  EXPECT_TRUE(std::isnan(s->centre[0]));
}

flight::ProbeDaqSeries RandomSeries(std::size_t n, bool reference, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pa(-2500.0, 2500.0);
  std::uniform_real_distribution<double> dt(0.0009, 0.0011);
  flight::ProbeDaqSeries s;
  double t = 1234.5;
  for (std::size_t i = 0; i < n; ++i) {
    t += dt(rng);
    s.time_s.push_back(t);
    s.centre.push_back(pa(rng));
    s.right.push_back(pa(rng));
    s.left.push_back(pa(rng));
    s.down.push_back(pa(rng));
    s.up.push_back(pa(rng));
    if (reference) s.reference_pa.push_back(95000.0 + pa(rng));
  }
  return s;
}

TEST(ProbeDaq, WriterRoundTripsToOneMicrosecondAndOneMillipascal) {
  const flight::ProbeDaqSeries in = RandomSeries(2000, true, 7);
  ProbeDaqWriteOptions options{"DAQ-5H", "0042", 1000.0};
  ASSERT_TRUE(options.Validate());
  const std::string csv = WriteProbeDaqCsv(in, options);
  auto file = ReadProbeDaqFile(csv);
  ASSERT_TRUE(file) << file.error().ToString();
  EXPECT_EQ(file->device, "DAQ-5H");
  EXPECT_EQ(file->serial, "0042");
  EXPECT_EQ(file->sample_rate_hz, 1000.0);
  const flight::ProbeDaqSeries& out = file->series;
  ASSERT_EQ(out.size(), in.size());
  ASSERT_EQ(out.reference_pa.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    ASSERT_NEAR(out.time_s[i], in.time_s[i], 0.5e-6 + 1e-12);
    ASSERT_NEAR(out.centre[i], in.centre[i], 0.5e-3 + 1e-9);
    ASSERT_NEAR(out.right[i], in.right[i], 0.5e-3 + 1e-9);
    ASSERT_NEAR(out.left[i], in.left[i], 0.5e-3 + 1e-9);
    ASSERT_NEAR(out.down[i], in.down[i], 0.5e-3 + 1e-9);
    ASSERT_NEAR(out.up[i], in.up[i], 0.5e-3 + 1e-9);
    ASSERT_NEAR(out.reference_pa[i], in.reference_pa[i], 0.5e-3 + 1e-9);
  }
  EXPECT_EQ(WriteProbeDaqCsv(out, options), csv);
}

TEST(ProbeDaq, WriterFormatIsExact) {
  flight::ProbeDaqSeries s;
  s.time_s = {0.0000015};
  s.centre = {612.5};
  s.right = {-10.25};
  s.left = {20.0004};
  s.down = {-0.0006};
  s.up = {1e5};
  EXPECT_EQ(WriteProbeDaqCsv(s, {}),
            "# probecal.probe-daq v1\n# units: Pa\ntime_s,p1_pa,p2_pa,p3_pa,p4_pa,p5_pa\n"
            "0.000002,612.500,-10.250,20.000,-0.001,100000.000\n");
  ProbeDaqWriteOptions bad{"two\nlines", "", std::nullopt};
  EXPECT_FALSE(bad.Validate());
  EXPECT_FALSE(ProbeDaqWriteOptions({"", "", -1.0}).Validate());
  // The writer never breaks the file, even with invalid options.
  auto r = ReadProbeDaqFile(WriteProbeDaqCsv(s, bad));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->device, "two lines");
}

}  // namespace
}  // namespace probecal::instruments
