// The WMO UASDC reference converter's sample profile (tests/data/output/wmo-uasdc, 16 real rows)
// through our writer: the file name and time coverage of the reference example, the values the
// converter documents (REFERENCE 9.1 worked record), and the mixing ratio against the sample's
// own dew point.
#include <netcdf.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <string>

#include "probecal/core/atmosphere.hpp"
#include "probecal/core/delimited_text.hpp"
#include "probecal/core/file_io.hpp"
#include "probecal/core/output/wind_netcdf.hpp"
#include "wind_test_series.hpp"

namespace probecal::output {
namespace {

namespace fs = std::filesystem;

// "2023-03-27 02:58:04.380172413" -> Unix seconds.
double ParseUtc(const std::string& s) {
  using namespace std::chrono;
  const int y = std::stoi(s.substr(0, 4));
  const unsigned mo = static_cast<unsigned>(std::stoi(s.substr(5, 2)));
  const unsigned d = static_cast<unsigned>(std::stoi(s.substr(8, 2)));
  const sys_days date{year{y} / month{mo} / day{d}};
  const double seconds_of_day = std::stod(s.substr(11, 2)) * 3600.0 +
                                std::stod(s.substr(14, 2)) * 60.0 + std::stod(s.substr(17));
  return static_cast<double>(date.time_since_epoch().count()) * 86400.0 + seconds_of_day;
}

struct Sample {
  flight::WindSeries series;
  std::vector<double> dew_point_k;
};

Sample ReadSample() {
  const auto bytes =
      ReadFileBytes(fs::path(PROBECAL_TEST_DATA_DIR) / "output/wmo-uasdc/raw_uasdc_head.csv");
  EXPECT_TRUE(bytes);
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  Sample sample;
  flight::WindSeries& s = sample.series;
  const auto lines = text::SplitLines(*bytes);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto f = text::SplitFields(lines[i].text, ',');
    if (f.size() < 16) continue;
    auto num = [&](std::size_t k) { return *text::ParseDouble(f[k]); };
    s.time_unix_s.push_back(ParseUtc(f[4]));
    s.lat_deg.push_back(num(1));
    s.lon_deg.push_back(num(2));
    s.altitude_m.push_back(num(3));
    s.air_temperature_k.push_back(num(5) + 273.15);
    sample.dew_point_k.push_back(num(6) + 273.15);
    s.relative_humidity_pct.push_back(num(7));
    s.air_pressure_pa.push_back(num(8));
    const double speed = num(12);
    const double from = num(13);
    s.speed.push_back(speed);
    s.from_direction_deg.push_back(from);
    // Wind from `from` blows toward from + 180 degrees.
    s.eastward.push_back(-speed * std::sin(from * kDeg));
    s.northward.push_back(-speed * std::cos(from * kDeg));
    s.upward.push_back(kNan);
    s.flags.push_back(0);
  }
  return sample;
}

TEST(WmoSample, FileNameCoverageAndValues) {
  const Sample sample = ReadSample();
  const flight::WindSeries& s = sample.series;
  ASSERT_EQ(s.size(), 16U);
  EXPECT_EQ(s.time_unix_s[0], 1679885884.0);  // REFERENCE 9.1 worked record

  const auto name = UasdcFileName("7", "00001", s.time_unix_s.front());
  ASSERT_TRUE(name);
  EXPECT_EQ(*name, "UASDC_007_00001_20230327025804Z.nc");

  const testing::ScratchDir dir;
  const fs::path file = dir.path() / *name;
  flight::WindProvenance p;
  p.platform_name = "00001";
  p.flight_id = "raw_uasdc";
  ASSERT_TRUE(WriteWindNetcdf(file, s, p));

  if (const auto header = testing::Ncdump("-h", file)) {
    EXPECT_NE(header->find(":time_coverage_start = \"2023-03-27T02:58:04Z\""), std::string::npos)
        << *header;
    EXPECT_NE(header->find(":time_coverage_end = \"2023-03-27T02:58:09.702586Z\""),
              std::string::npos)
        << *header;
  }

  int ncid = -1;
  ASSERT_EQ(nc_open(file.c_str(), NC_NOWRITE, &ncid), NC_NOERR);
  auto read = [&](const char* var) {
    int varid = -1;
    EXPECT_EQ(nc_inq_varid(ncid, var, &varid), NC_NOERR) << var;
    std::vector<double> v(s.size());
    EXPECT_EQ(nc_get_var_double(ncid, varid, v.data()), NC_NOERR) << var;
    return v;
  };
  const auto t = read("time");
  const auto temperature = read("air_temperature");
  const auto pressure = read("air_pressure");
  const auto r = read("humidity_mixing_ratio");
  const auto direction = read("wind_direction");
  EXPECT_EQ(t[0], 1679885884.0);
  EXPECT_NEAR(temperature[0], 278.321054705882341, 1e-9);  // 5.171054705882341 degC
  EXPECT_EQ(pressure[0], 95612.66834365323);
  EXPECT_EQ(direction[0], 182.5618221379425);
  double lon_max = 0.0;
  ASSERT_EQ(nc_get_att_double(ncid, NC_GLOBAL, "geospatial_lon_max", &lon_max), NC_NOERR);
  EXPECT_EQ(lon_max, 6.944007);
  nc_close(ncid);

  // The sample also gives the dew point: e = e_s(Td) is a second route to the mixing ratio.
  // Its converter used another saturation formula, so the routes agree to a few tenths of a %.
  constexpr double kEps = atmosphere::kGasConstantDryAir / atmosphere::kGasConstantWaterVapour;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double e = atmosphere::SaturationVapourPressure(sample.dew_point_k[i]);
    const double from_dew_point = kEps * e / (pressure[i] - e);
    EXPECT_NEAR(r[i] / from_dew_point, 1.0, 0.005) << i;
    EXPECT_GT(r[i], 0.004);
    EXPECT_LT(r[i], 0.006);
  }
}

}  // namespace
}  // namespace probecal::output
