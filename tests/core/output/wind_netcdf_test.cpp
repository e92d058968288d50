// WriteWindNetcdf: the header as ncdump shows it (names, units, standard names, CF/WMO globals),
// the values as libnetcdf reads them (exact), the derived mixing ratio, atomic writes.
#include <netcdf.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "probecal/core/output/wind_netcdf.hpp"
#include "wind_test_series.hpp"

namespace probecal::output {
namespace {

namespace fs = std::filesystem;
using testing::Ncdump;
using testing::SameColumn;
using testing::ScratchDir;
using testing::SyntheticProvenance;
using testing::SyntheticWindSeries;

NetcdfWriteOptions FixedOptions() {
  NetcdfWriteOptions o;
  o.institution = "Lab of Flight";
  o.date_created = "2024-01-02T03:04:05Z";
  return o;
}

std::vector<double> ReadDoubles(int ncid, const char* name, std::size_t n) {
  int varid = -1;
  EXPECT_EQ(nc_inq_varid(ncid, name, &varid), NC_NOERR) << name;
  std::vector<double> values(n);
  EXPECT_EQ(nc_get_var_double(ncid, varid, values.data()), NC_NOERR) << name;
  return values;
}

std::string ReadText(int ncid, int varid, const char* name) {
  std::size_t len = 0;
  if (nc_inq_attlen(ncid, varid, name, &len) != NC_NOERR) return "(absent)";
  std::string s(len, '\0');
  EXPECT_EQ(nc_get_att_text(ncid, varid, name, s.data()), NC_NOERR);
  return s;
}

TEST(WindNetcdf, NcdumpShowsCfNamesUnitsAndGlobals) {
  const ScratchDir dir;
  const fs::path file = dir.path() / "wind.nc";
  ASSERT_TRUE(
      WriteWindNetcdf(file, SyntheticWindSeries(50), SyntheticProvenance(), FixedOptions()));
  const auto header = Ncdump("-h", file);
  if (!header) GTEST_SKIP() << "ncdump is not installed";
  const auto kind = Ncdump("-k", file);
  EXPECT_EQ(*kind, "netCDF-4 classic model\n");

  const std::vector<std::string> expected = {
      "obs = 50 ;",
      "double time(obs) ;",
      "time:units = \"seconds since 1970-01-01T00:00:00Z\" ;",
      "time:standard_name = \"time\" ;",
      "time:axis = \"T\" ;",
      "time:calendar = \"standard\" ;",
      "lat:units = \"degrees_north\" ;",
      "lat:standard_name = \"latitude\" ;",
      "lon:units = \"degrees_east\" ;",
      "lon:standard_name = \"longitude\" ;",
      "altitude:units = \"m\" ;",
      "altitude:standard_name = \"altitude\" ;",
      "altitude:positive = \"up\" ;",
      "double eastward_wind(obs) ;",
      "eastward_wind:_FillValue = NaN ;",
      "eastward_wind:units = \"m s-1\" ;",
      "eastward_wind:standard_name = \"eastward_wind\" ;",
      "eastward_wind:coordinates = \"time lat lon altitude\" ;",
      "eastward_wind:processing_level = \"b1\" ;",
      "northward_wind:standard_name = \"northward_wind\" ;",
      "upward_air_velocity:standard_name = \"upward_air_velocity\" ;",
      "wind_speed:units = \"m s-1\" ;",
      "wind_speed:standard_name = \"wind_speed\" ;",
      "wind_direction:units = \"degree\" ;",
      "wind_direction:standard_name = \"wind_from_direction\" ;",
      "air_temperature:units = \"K\" ;",
      "air_temperature:standard_name = \"air_temperature\" ;",
      "relative_humidity:units = \"%\" ;",
      "relative_humidity:standard_name = \"relative_humidity\" ;",
      "air_pressure:units = \"Pa\" ;",
      "air_pressure:standard_name = \"air_pressure\" ;",
      "humidity_mixing_ratio:units = \"kg kg-1\" ;",
      "humidity_mixing_ratio:standard_name = \"humidity_mixing_ratio\" ;",
      "platform_roll:standard_name = \"platform_roll_starboard_down\" ;",
      "platform_pitch:standard_name = \"platform_pitch_fore_up\" ;",
      "platform_yaw:standard_name = \"platform_orientation\" ;",
      "platform_yaw:units = \"degree\" ;",
      "platform_speed_wrt_air:standard_name = \"platform_speed_wrt_air\" ;",
      "angle_of_attack:units = \"degree\" ;",
      "angle_of_attack:long_name = \"angle of attack\" ;",
      "sideslip_angle:units = \"degree\" ;",
      "int quality_flag(obs) ;",
      "quality_flag:flag_masks = 1, 2, 4, 8 ;",
      "quality_flag:flag_meanings = \"low_denominator outside_cone outside_speed invalid\" ;",
      ":Conventions = \"CF-1.8, WMO-CF-1.0\" ;",
      ":wmo__cf_profile = \"FM 303-2024\" ;",
      ":featureType = \"trajectory\" ;",
      ":institution = \"Lab of Flight\" ;",
      ":history = \"probecal flight --config flight.json -o out.nc\" ;",
      ":platform_name = \"00001\" ;",
      ":flight_id = \"F0042\" ;",
      ":probe_name = \"Kirk\" ;",
      ":calibration_version = \"3\" ;",
      ":calibration_source = \"database:/tmp/lab.db\" ;",
      ":corrections_applied = \"time alignment, bias correction\" ;",
      ":software_version = \"probecal 0.1.0\" ;",
      ":processing_level = \"b1\" ;",
      ":time_coverage_start = \"2023-03-27T02:58:04Z\" ;",
      ":time_coverage_end = \"2023-03-27T02:58:08.9Z\" ;",
      ":date_created = \"2024-01-02T03:04:05Z\" ;",
      ":geospatial_lat_units = \"degrees_north\" ;",
      ":geospatial_vertical_positive = \"up\" ;",
  };
  for (const std::string& line : expected) {
    EXPECT_NE(header->find(line), std::string::npos) << "missing: " << line << "\n" << *header;
  }
  // No standard name for angle of attack or sideslip in CF; flags have no units.
  EXPECT_EQ(header->find("angle_of_attack:standard_name"), std::string::npos);
  EXPECT_EQ(header->find("quality_flag:units"), std::string::npos);
  EXPECT_EQ(header->find("time:coordinates"), std::string::npos);
}

TEST(WindNetcdf, LibnetcdfReadsTheValuesBackExactly) {
  const ScratchDir dir;
  const fs::path file = dir.path() / "wind.nc";
  const flight::WindSeries s = SyntheticWindSeries(1000, 7);
  ASSERT_TRUE(WriteWindNetcdf(file, s, SyntheticProvenance(), FixedOptions()));
  int ncid = -1;
  ASSERT_EQ(nc_open(file.c_str(), NC_NOWRITE, &ncid), NC_NOERR);
  int format = 0;
  ASSERT_EQ(nc_inq_format(ncid, &format), NC_NOERR);
  EXPECT_EQ(format, NC_FORMAT_NETCDF4_CLASSIC);
  const std::size_t n = s.size();
  EXPECT_TRUE(SameColumn(ReadDoubles(ncid, "time", n), s.time_unix_s));
  EXPECT_TRUE(SameColumn(ReadDoubles(ncid, "lat", n), s.lat_deg));
  EXPECT_TRUE(SameColumn(ReadDoubles(ncid, "lon", n), s.lon_deg));
  EXPECT_TRUE(SameColumn(ReadDoubles(ncid, "altitude", n), s.altitude_m));
  EXPECT_TRUE(SameColumn(ReadDoubles(ncid, "eastward_wind", n), s.eastward));
  EXPECT_TRUE(SameColumn(ReadDoubles(ncid, "northward_wind", n), s.northward));
  EXPECT_TRUE(SameColumn(ReadDoubles(ncid, "upward_air_velocity", n), s.upward));
  EXPECT_TRUE(SameColumn(ReadDoubles(ncid, "wind_speed", n), s.speed));
  EXPECT_TRUE(SameColumn(ReadDoubles(ncid, "wind_direction", n), s.from_direction_deg));
  EXPECT_TRUE(SameColumn(ReadDoubles(ncid, "air_temperature", n), s.air_temperature_k));
  EXPECT_TRUE(SameColumn(ReadDoubles(ncid, "relative_humidity", n), s.relative_humidity_pct));
  EXPECT_TRUE(SameColumn(ReadDoubles(ncid, "air_pressure", n), s.air_pressure_pa));
  EXPECT_TRUE(SameColumn(ReadDoubles(ncid, "platform_roll", n), s.roll_deg));
  EXPECT_TRUE(SameColumn(ReadDoubles(ncid, "platform_pitch", n), s.pitch_deg));
  EXPECT_TRUE(SameColumn(ReadDoubles(ncid, "platform_yaw", n), s.yaw_deg));
  EXPECT_TRUE(SameColumn(ReadDoubles(ncid, "platform_speed_wrt_air", n), s.airspeed_mps));
  EXPECT_TRUE(SameColumn(ReadDoubles(ncid, "angle_of_attack", n), s.alpha_deg));
  EXPECT_TRUE(SameColumn(ReadDoubles(ncid, "sideslip_angle", n), s.beta_deg));
  int flags_id = -1;
  ASSERT_EQ(nc_inq_varid(ncid, "quality_flag", &flags_id), NC_NOERR);
  std::vector<int> flags(n);
  ASSERT_EQ(nc_get_var_int(ncid, flags_id, flags.data()), NC_NOERR);
  for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(static_cast<std::uint32_t>(flags[i]), s.flags[i]);

  // Row 0: T = 278.321 K, RH = 50 %, p = 95612.67 Pa. By hand (paper 001 Eq. 16):
  // e_s = 880.34144 Pa, e = 440.17072 Pa, r = (287.058 / 461.495) e / (p - e) = 2.8768176e-3.
  const std::vector<double> r = ReadDoubles(ncid, "humidity_mixing_ratio", n);
  EXPECT_NEAR(r[0], 2.8768176076e-3, 1e-12);
  EXPECT_TRUE(std::isnan(r[2]));  // RH missing
  EXPECT_TRUE(std::isnan(r[3]));  // T, RH and p missing
  EXPECT_FALSE(std::isnan(r[1]));

  // Chunked and deflated (level 1, shuffle) by default.
  int shuffle = 0, deflate = 0, level = 0;
  ASSERT_EQ(nc_inq_var_deflate(ncid, flags_id, &shuffle, &deflate, &level), NC_NOERR);
  EXPECT_EQ(shuffle, 1);
  EXPECT_EQ(deflate, 1);
  EXPECT_EQ(level, 1);
  EXPECT_EQ(ReadText(ncid, NC_GLOBAL, "title"), "UAS wind from a five-hole probe");
  double lat_min = 0.0, lat_max = 0.0;
  ASSERT_EQ(nc_get_att_double(ncid, NC_GLOBAL, "geospatial_lat_min", &lat_min), NC_NOERR);
  ASSERT_EQ(nc_get_att_double(ncid, NC_GLOBAL, "geospatial_lat_max", &lat_max), NC_NOERR);
  EXPECT_EQ(lat_min, *std::min_element(s.lat_deg.begin(), s.lat_deg.end()));
  EXPECT_EQ(lat_max, *std::max_element(s.lat_deg.begin(), s.lat_deg.end()));
  nc_close(ncid);
}

TEST(WindNetcdf, HumidityMixingRatioByHandAndNanWhenUnknown) {
  EXPECT_NEAR(HumidityMixingRatio(278.321, 50.0, 95612.67), 2.8768176076e-3, 1e-12);
  // Saturated at 20 degC, 1000 hPa: e_s = 2331.215 Pa (Eq. 16), r = 0.62202 e / (p - e).
  EXPECT_NEAR(HumidityMixingRatio(293.15, 100.0, 100000.0), 0.0148466750, 1e-9);
  EXPECT_TRUE(std::isnan(HumidityMixingRatio(std::nan(""), 50.0, 95000.0)));
  EXPECT_TRUE(std::isnan(HumidityMixingRatio(280.0, std::nan(""), 95000.0)));
  EXPECT_TRUE(std::isnan(HumidityMixingRatio(280.0, 50.0, std::nan(""))));
  EXPECT_TRUE(std::isnan(HumidityMixingRatio(280.0, 50.0, 100.0)));  // p below e
}

TEST(WindNetcdf, EmptyOptionalColumnsAreWrittenAsFill) {
  const ScratchDir dir;
  const fs::path file = dir.path() / "wind.nc";
  flight::WindSeries s = SyntheticWindSeries(20);
  s.air_temperature_k.clear();
  s.flags.clear();
  ASSERT_TRUE(WriteWindNetcdf(file, s, {}, FixedOptions()));
  int ncid = -1;
  ASSERT_EQ(nc_open(file.c_str(), NC_NOWRITE, &ncid), NC_NOERR);
  for (const double t : ReadDoubles(ncid, "air_temperature", 20)) EXPECT_TRUE(std::isnan(t));
  for (const double r : ReadDoubles(ncid, "humidity_mixing_ratio", 20)) EXPECT_TRUE(std::isnan(r));
  nc_close(ncid);
}

TEST(WindNetcdf, EllipsoidAltitudeAndUncompressedStorage) {
  const ScratchDir dir;
  const fs::path file = dir.path() / "wind.nc";
  NetcdfWriteOptions o = FixedOptions();
  o.altitude_datum = AltitudeDatum::kEllipsoid;
  o.deflate_level = 0;
  o.processing_level = "a1";
  o.site_terrain_elevation_height = "3200m";
  ASSERT_TRUE(WriteWindNetcdf(file, SyntheticWindSeries(10), {}, o));
  int ncid = -1;
  ASSERT_EQ(nc_open(file.c_str(), NC_NOWRITE, &ncid), NC_NOERR);
  int varid = -1;
  ASSERT_EQ(nc_inq_varid(ncid, "altitude", &varid), NC_NOERR);
  EXPECT_EQ(ReadText(ncid, varid, "standard_name"), "height_above_reference_ellipsoid");
  EXPECT_EQ(ReadText(ncid, varid, "processing_level"), "a1");
  int storage = -1;
  ASSERT_EQ(nc_inq_var_chunking(ncid, varid, &storage, nullptr), NC_NOERR);
  EXPECT_EQ(storage, NC_CONTIGUOUS);
  EXPECT_EQ(ReadText(ncid, NC_GLOBAL, "site_terrain_elevation_height"), "3200m");
  nc_close(ncid);
}

TEST(WindNetcdf, UnwritablePathIsNamedAndNothingIsLeftBehind) {
  const ScratchDir dir;
  const fs::path missing = dir.path() / "no" / "such" / "folder" / "wind.nc";
  auto s = WriteWindNetcdf(missing, SyntheticWindSeries(10), {}, FixedOptions());
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().code, ErrorCode::kIo);
  EXPECT_EQ(s.error().file, missing.string());
  EXPECT_NE(s.error().ToString().find(missing.string()), std::string::npos);
  EXPECT_EQ(dir.EntryCount(), 0);

  // The target is a folder: refused before anything is written.
  const fs::path folder = dir.path() / "taken.nc";
  fs::create_directory(folder);
  s = WriteWindNetcdf(folder, SyntheticWindSeries(10), {}, FixedOptions());
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().file, folder.string());
  EXPECT_NE(s.error().message.find("folder"), std::string::npos) << s.error().ToString();
  EXPECT_EQ(dir.EntryCount(), 1);
  EXPECT_TRUE(fs::is_empty(folder));
}

TEST(WindNetcdf, FailedWriteKeepsThePreviousFile) {
  const ScratchDir dir;
  const fs::path file = dir.path() / "wind.nc";
  ASSERT_TRUE(WriteWindNetcdf(file, SyntheticWindSeries(10), {}, FixedOptions()));
  const auto size = fs::file_size(file);
  flight::WindSeries bad = SyntheticWindSeries(10);
  bad.time_unix_s[4] = bad.time_unix_s[3] - 1.0;
  const auto s = WriteWindNetcdf(file, bad, {}, FixedOptions());
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(s.error().file, file.string());
  EXPECT_NE(s.error().message.find("row 4"), std::string::npos) << s.error().message;
  EXPECT_EQ(fs::file_size(file), size);
  EXPECT_EQ(dir.EntryCount(), 1);
}

TEST(WindNetcdf, InvalidSeriesProvenanceAndOptionsAreRefused) {
  const ScratchDir dir;
  const fs::path file = dir.path() / "wind.nc";
  flight::WindSeries s = SyntheticWindSeries(10);
  s.eastward.pop_back();
  auto r = WriteWindNetcdf(file, s, {}, FixedOptions());
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("eastward_wind"), std::string::npos) << r.error().message;
  EXPECT_FALSE(WriteWindNetcdf(file, flight::WindSeries{}, {}, FixedOptions()));
  s = SyntheticWindSeries(10);
  s.time_unix_s[2] = std::nan("");
  EXPECT_FALSE(WriteWindNetcdf(file, s, {}, FixedOptions()));
  flight::WindProvenance p;
  p.corrections_applied = {"a,b"};
  EXPECT_FALSE(WriteWindNetcdf(file, SyntheticWindSeries(10), p, FixedOptions()));
  NetcdfWriteOptions o = FixedOptions();
  o.deflate_level = 10;
  EXPECT_FALSE(o.Validate());
  EXPECT_FALSE(WriteWindNetcdf(file, SyntheticWindSeries(10), {}, o));
  o = FixedOptions();
  o.chunk_rows = 0;
  EXPECT_FALSE(o.Validate());
  o = FixedOptions();
  o.processing_level.clear();
  EXPECT_FALSE(o.Validate());
  EXPECT_TRUE(FixedOptions().Validate());
  EXPECT_EQ(dir.EntryCount(), 0);
}

// 240 k rows (40 min at 100 Hz): written and deflated to well below the 40 MB of raw doubles.
// The time it takes is measured by tests/bench/output_bench.cpp.
TEST(WindNetcdf, LongSeriesDeflatesToAReasonableSize) {
  const ScratchDir dir;
  const fs::path file = dir.path() / "long.nc";
  const flight::WindSeries s = SyntheticWindSeries(240'000, 3);
  ASSERT_TRUE(WriteWindNetcdf(file, s, SyntheticProvenance(), FixedOptions()));
  const double raw_bytes = 240'000.0 * (19 * 8 + 4);  // 19 double variables + the flags
  const double size = static_cast<double>(fs::file_size(file));
  EXPECT_LT(size, 0.75 * raw_bytes) << size;
  const auto back = ReadWindNetcdf(file);
  ASSERT_TRUE(back) << back.error().ToString();
  EXPECT_EQ(back->size(), s.size());
  EXPECT_TRUE(SameColumn(back->eastward, s.eastward));
}

TEST(WindNetcdf, QuantizedFilesKeepTheSignificantDigitsAndShrink) {
  const ScratchDir dir;
  const flight::WindSeries s = SyntheticWindSeries(20'000, 4);
  NetcdfWriteOptions o = FixedOptions();
  ASSERT_TRUE(WriteWindNetcdf(dir.path() / "lossless.nc", s, {}, o));
  o.significant_digits = 6;
  const auto written = WriteWindNetcdf(dir.path() / "q6.nc", s, {}, o);
  ASSERT_TRUE(written) << written.error().ToString();
  EXPECT_LT(fs::file_size(dir.path() / "q6.nc"), 0.7 * fs::file_size(dir.path() / "lossless.nc"));
  const auto back = ReadWindNetcdf(dir.path() / "q6.nc");
  ASSERT_TRUE(back) << back.error().ToString();
  EXPECT_TRUE(SameColumn(back->time_unix_s, s.time_unix_s));  // coordinates stay exact
  EXPECT_TRUE(SameColumn(back->lat_deg, s.lat_deg));
  EXPECT_FALSE(SameColumn(back->eastward, s.eastward));
  // 20 mantissa bits: relative error at most 2^-21 = 4.8e-7; NaN stays NaN.
  for (std::size_t i = 0; i < s.size(); ++i) {
    ASSERT_NEAR(back->eastward[i], s.eastward[i], 4.8e-7 * std::abs(s.eastward[i])) << i;
    ASSERT_EQ(std::isnan(back->air_pressure_pa[i]), std::isnan(s.air_pressure_pa[i])) << i;
    if (!std::isnan(s.air_pressure_pa[i])) {
      ASSERT_NEAR(back->air_pressure_pa[i], s.air_pressure_pa[i], 4.8e-7 * 1e5) << i;
    }
  }
  int ncid = -1;
  ASSERT_EQ(nc_open((dir.path() / "q6.nc").c_str(), NC_NOWRITE, &ncid), NC_NOERR);
  int varid = -1, nsb = 0;
  int format = 0;
  ASSERT_EQ(nc_inq_format(ncid, &format), NC_NOERR);
  EXPECT_EQ(format, NC_FORMAT_NETCDF4_CLASSIC);
  ASSERT_EQ(nc_inq_varid(ncid, "eastward_wind", &varid), NC_NOERR);
  ASSERT_EQ(nc_get_att_int(ncid, varid, "quantization_nsb", &nsb), NC_NOERR);
  EXPECT_EQ(nsb, 20);  // ceil(6 log2(10))
  ASSERT_EQ(nc_inq_varid(ncid, "time", &varid), NC_NOERR);
  EXPECT_EQ(nc_inq_attid(ncid, varid, "quantization_nsb", nullptr), NC_ENOTATT);
  nc_close(ncid);
  o.significant_digits = 16;
  EXPECT_FALSE(o.Validate());
}

}  // namespace
}  // namespace probecal::output
