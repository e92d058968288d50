// ReadWindNetcdf: our files back exactly with their provenance; foreign or damaged files give
// errors that name the file and the variable.
#include <netcdf.h>

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "probecal/core/output/wind_netcdf.hpp"
#include "wind_test_series.hpp"

namespace probecal::output {
namespace {

namespace fs = std::filesystem;
using testing::SameColumn;
using testing::ScratchDir;
using testing::SyntheticProvenance;
using testing::SyntheticWindSeries;

TEST(WindNetcdfRead, RoundTripIsExactWithProvenance) {
  const ScratchDir dir;
  const fs::path file = dir.path() / "wind.nc";
  const flight::WindSeries s = SyntheticWindSeries(777, 5);
  const flight::WindProvenance p = SyntheticProvenance();
  ASSERT_TRUE(WriteWindNetcdf(file, s, p));
  flight::WindProvenance q;
  const auto back = ReadWindNetcdf(file, &q);
  ASSERT_TRUE(back) << back.error().ToString();
  EXPECT_TRUE(SameColumn(back->time_unix_s, s.time_unix_s));
  EXPECT_TRUE(SameColumn(back->lat_deg, s.lat_deg));
  EXPECT_TRUE(SameColumn(back->lon_deg, s.lon_deg));
  EXPECT_TRUE(SameColumn(back->altitude_m, s.altitude_m));
  EXPECT_TRUE(SameColumn(back->eastward, s.eastward));
  EXPECT_TRUE(SameColumn(back->northward, s.northward));
  EXPECT_TRUE(SameColumn(back->upward, s.upward));
  EXPECT_TRUE(SameColumn(back->speed, s.speed));
  EXPECT_TRUE(SameColumn(back->from_direction_deg, s.from_direction_deg));
  EXPECT_TRUE(SameColumn(back->air_temperature_k, s.air_temperature_k));
  EXPECT_TRUE(SameColumn(back->relative_humidity_pct, s.relative_humidity_pct));
  EXPECT_TRUE(SameColumn(back->air_pressure_pa, s.air_pressure_pa));
  EXPECT_TRUE(SameColumn(back->roll_deg, s.roll_deg));
  EXPECT_TRUE(SameColumn(back->pitch_deg, s.pitch_deg));
  EXPECT_TRUE(SameColumn(back->yaw_deg, s.yaw_deg));
  EXPECT_TRUE(SameColumn(back->airspeed_mps, s.airspeed_mps));
  EXPECT_TRUE(SameColumn(back->alpha_deg, s.alpha_deg));
  EXPECT_TRUE(SameColumn(back->beta_deg, s.beta_deg));
  EXPECT_EQ(back->flags, s.flags);
  EXPECT_EQ(q.probe_name, p.probe_name);
  EXPECT_EQ(q.calibration_version, p.calibration_version);
  EXPECT_EQ(q.calibration_source, p.calibration_source);
  EXPECT_EQ(q.corrections_applied, p.corrections_applied);
  EXPECT_EQ(q.software_version, p.software_version);
  EXPECT_EQ(q.flight_id, p.flight_id);
  EXPECT_EQ(q.platform_name, p.platform_name);
  EXPECT_EQ(q.history, p.history);
}

TEST(WindNetcdfRead, HighFlagBitsSurvive) {
  const ScratchDir dir;
  const fs::path file = dir.path() / "wind.nc";
  flight::WindSeries s = SyntheticWindSeries(3);
  s.flags = {0x80000000U, 0xFFFFFFFFU, 0U};
  ASSERT_TRUE(WriteWindNetcdf(file, s, {}));
  const auto back = ReadWindNetcdf(file);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->flags, s.flags);
}

TEST(WindNetcdfRead, MissingOrForeignFileNamesTheFile) {
  const ScratchDir dir;
  const fs::path missing = dir.path() / "absent.nc";
  auto r = ReadWindNetcdf(missing);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kIo);
  EXPECT_EQ(r.error().file, missing.string());

  const fs::path text = dir.path() / "not-netcdf.nc";
  std::ofstream(text) << "time,lat\n1,2\n";
  r = ReadWindNetcdf(text);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().file, text.string());
}

// A file with only the obs dimension and the given variables (units per variable).
fs::path MakeFile(const fs::path& dir, const char* name,
                  const std::vector<std::pair<const char*, const char*>>& variables,
                  const char* dimension = "obs") {
  const fs::path file = dir / name;
  int ncid = -1;
  EXPECT_EQ(nc_create(file.c_str(), NC_NETCDF4 | NC_CLASSIC_MODEL, &ncid), NC_NOERR);
  int dim = -1;
  EXPECT_EQ(nc_def_dim(ncid, dimension, 4, &dim), NC_NOERR);
  for (const auto& [var, units] : variables) {
    int varid = -1;
    EXPECT_EQ(nc_def_var(ncid, var, NC_DOUBLE, 1, &dim, &varid), NC_NOERR);
    nc_put_att_text(ncid, varid, "units", std::strlen(units), units);
  }
  EXPECT_EQ(nc_close(ncid), NC_NOERR);
  return file;
}

TEST(WindNetcdfRead, MissingVariableIsNamed) {
  const ScratchDir dir;
  const fs::path file =
      MakeFile(dir.path(), "partial.nc",
               {{"time", "seconds since 1970-01-01T00:00:00Z"}, {"lat", "degrees_north"}});
  const auto r = ReadWindNetcdf(file);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().file, file.string());
  EXPECT_NE(r.error().message.find("variable 'lon': missing"), std::string::npos)
      << r.error().ToString();
}

TEST(WindNetcdfRead, WrongUnitsAreNamed) {
  const ScratchDir dir;
  const fs::path file =
      MakeFile(dir.path(), "days.nc", {{"time", "days since 1970-01-01"}, {"lat", "degrees"}});
  const auto r = ReadWindNetcdf(file);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("variable 'time'"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("days since 1970-01-01"), std::string::npos);
}

TEST(WindNetcdfRead, NoObsDimensionIsAnError) {
  const ScratchDir dir;
  const fs::path file = MakeFile(dir.path(), "rows.nc", {}, "rows");
  const auto r = ReadWindNetcdf(file);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("obs"), std::string::npos) << r.error().message;
}

}  // namespace
}  // namespace probecal::output
