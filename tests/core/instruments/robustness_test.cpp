// Every reader against damaged and wrong input: zero-length, every truncation of a small valid
// file, random byte flips (fixed seed), and input of the wrong type. A reader either succeeds
// or returns an Error that says where (line or byte offset); it never crashes (the sanitizer
// build and the fuzz targets check the memory side).
#include <gtest/gtest.h>

#include <functional>
#include <random>
#include <string>

#include "probecal/core/instruments/imet_xq.hpp"
#include "probecal/core/instruments/probe_daq.hpp"
#include "probecal/core/instruments/sonic.hpp"
#include "probecal/core/instruments/vn300.hpp"
#include "test_files.hpp"

namespace probecal::instruments {
namespace {

enum class Where { kLine, kOffset };

struct Reader {
  const char* name;
  std::function<std::optional<Error>(std::string_view)> read;  // nullopt on success
  Where where;
  std::string sample;
};

template <class R>
std::optional<Error> ErrorOf(const R& r) {
  if (r) return std::nullopt;
  return r.error();
}

std::string VnSample() {
  flight::InsSeries s;
  for (int i = 0; i < 3; ++i) {
    s.time_s.push_back(1.0 + 0.01 * i);
    s.gps_time_s.push_back(1.4e9 + i);
    for (auto* v : {&s.yaw_deg, &s.pitch_deg, &s.roll_deg, &s.p_rad_s, &s.q_rad_s, &s.r_rad_s,
                    &s.lat_deg, &s.lon_deg, &s.alt_m, &s.vn, &s.ve, &s.vd}) {
      v->push_back(0.5 * i + 1.0);
    }
    s.ins_status.push_back(6);
  }
  return EncodeVn300Binary(s);
}

std::string FirstLines(const std::string& text, int count) {
  std::size_t end = 0;
  for (int i = 0; i < count && end != std::string::npos; ++i) end = text.find('\n', end + 1);
  return text.substr(0, end == std::string::npos ? text.size() : end + 1);
}

std::vector<Reader> Readers() {
  return {
      {"vn300", [](std::string_view b) { return ErrorOf(ReadVn300Stream(b)); }, Where::kOffset,
       VnSample()},
      {"imet-serial", [](std::string_view b) { return ErrorOf(ReadImetXq(b)); }, Where::kLine,
       "XQ,+095204,+2447,+0279,+2609,2022/06/16,17:02:10,+0686848852,+0608923753,+00063713,05\r\n"
       "XQ,+095210,+2449,+0279,+2607,2022/06/16,17:02:11,+0686848852,+0608923753,+00063713,05\r\n"},
      {"imet-pc-logger", [](std::string_view b) { return ErrorOf(ReadImetXq(b)); }, Where::kLine,
       FirstLines(testing::ReadFixture("instruments/imet/xq2_pc_logger_excerpt.csv"), 3)},
      {"probe-daq", [](std::string_view b) { return ErrorOf(ReadProbeDaqCsv(b)); }, Where::kLine,
       "# probecal.probe-daq v1\n# units: Pa\ntime_s,p1_pa,p2_pa,p3_pa,p4_pa,p5_pa\n"
       "0.000000,612.500,-10.250,20.125,-5.000,7.750\n0.001000,613.0,-10,20,-5.125,7.5\n"},
      {"sonic", [](std::string_view b) { return ErrorOf(ReadSonicCsv(b)); }, Where::kLine,
       "# probecal.sonic v1\n# height_m: 10\ntime,u_mps,v_mps,w_mps,t_k\n"
       "2026-06-01T12:00:00.050Z,3.25,-1.5,0.125,294.65\n"
       "2026-06-01T12:00:00.100Z,3.5,-1.25,0.1,294.4\n"},
  };
}

void ExpectLocated(const Reader& r, const Error& e, const std::string& what) {
  if (r.where == Where::kLine) {
    EXPECT_GT(e.line, 0) << r.name << " " << what << ": " << e.message;
  } else {
    EXPECT_GE(e.offset, 0) << r.name << " " << what << ": " << e.message;
  }
  EXPECT_FALSE(e.message.empty()) << r.name << " " << what;
}

TEST(InstrumentRobustness, SamplesAreValid) {
  for (const Reader& r : Readers()) {
    const auto e = r.read(r.sample);
    EXPECT_FALSE(e) << r.name << ": " << e->message;
  }
}

TEST(InstrumentRobustness, ZeroLengthIsALocatedError) {
  for (const Reader& r : Readers()) {
    const auto e = r.read("");
    ASSERT_TRUE(e) << r.name;
    ExpectLocated(r, *e, "empty");
  }
}

TEST(InstrumentRobustness, TruncatedAtEveryByte) {
  for (const Reader& r : Readers()) {
    std::size_t ok = 0;
    for (std::size_t n = 0; n < r.sample.size(); ++n) {
      const std::string cut = r.sample.substr(0, n);
      if (const auto e = r.read(cut)) {
        ExpectLocated(r, *e, "cut at " + std::to_string(n));
      } else {
        ++ok;
      }
    }
    // Some prefixes are whole files (e.g. ending after a complete row or packet).
    EXPECT_GT(ok, 0u) << r.name;
  }
}

TEST(InstrumentRobustness, RandomByteFlips) {
  std::mt19937 rng(20260601);
  for (const Reader& r : Readers()) {
    std::uniform_int_distribution<std::size_t> where(0, r.sample.size() - 1);
    std::uniform_int_distribution<int> bit(0, 7);
    std::size_t errors = 0;
    for (int trial = 0; trial < 1500; ++trial) {
      std::string damaged = r.sample;
      const int flips = 1 + trial % 4;
      for (int f = 0; f < flips; ++f) damaged[where(rng)] ^= static_cast<char>(1 << bit(rng));
      if (const auto e = r.read(damaged)) {
        ExpectLocated(r, *e, "flip trial " + std::to_string(trial));
        ++errors;
      }
    }
    EXPECT_GT(errors, 0u) << r.name;  // the damage is noticed
  }
}

TEST(InstrumentRobustness, WrongTypeOfInput) {
  const std::vector<Reader> readers = Readers();
  for (const Reader& r : readers) {
    for (const Reader& other : readers) {
      if (std::string_view(r.name).substr(0, 4) == std::string_view(other.name).substr(0, 4)) {
        continue;
      }
      const auto e = r.read(other.sample);
      ASSERT_TRUE(e) << r.name << " accepted a " << other.name << " file";
      ExpectLocated(r, *e, std::string("given ") + other.name);
    }
  }
  // The VN reader finds no packet in text; the CSV readers stop at line 1 of binary.
  EXPECT_EQ(readers[0].read(readers[3].sample)->offset, 0);
  EXPECT_EQ(readers[3].read(readers[0].sample)->line, 1);
  EXPECT_EQ(readers[4].read(readers[0].sample)->line, 1);
  EXPECT_EQ(readers[1].read(readers[0].sample)->line, 1);
}

}  // namespace
}  // namespace probecal::instruments
