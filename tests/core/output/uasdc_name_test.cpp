// UasdcFileName: the WMO UASDC naming rule (REFERENCE 9.1), seconds included.
#include <gtest/gtest.h>

#include <cmath>

#include "probecal/core/output/wind_netcdf.hpp"

namespace probecal::output {
namespace {

TEST(UasdcFileName, WorkedExampleOfTheReferenceConverter) {
  // First row of raw_uasdc.csv: 2023-03-27 02:58:04 UTC = 1679885884 s.
  const auto name = UasdcFileName("007", "00001", 1679885884.0);
  ASSERT_TRUE(name) << name.error().ToString();
  EXPECT_EQ(*name, "UASDC_007_00001_20230327025804Z.nc");
}

TEST(UasdcFileName, PadsTheOperatorAndTruncatesToTheSecond) {
  EXPECT_EQ(*UasdcFileName("7", "AB1", 1679885884.999), "UASDC_007_AB1_20230327025804Z.nc");
  EXPECT_EQ(*UasdcFileName("42", "x", 0.0), "UASDC_042_x_19700101000000Z.nc");
  // 2024-02-29T23:59:59Z (leap day) = 1709251199 s.
  EXPECT_EQ(*UasdcFileName("123", "ZZZZZ", 1709251199.5), "UASDC_123_ZZZZZ_20240229235959Z.nc");
}

TEST(UasdcFileName, RefusesBadIdsAndTimes) {
  EXPECT_FALSE(UasdcFileName("", "00001", 0.0));
  EXPECT_FALSE(UasdcFileName("1234", "00001", 0.0));
  EXPECT_FALSE(UasdcFileName("0a7", "00001", 0.0));
  EXPECT_FALSE(UasdcFileName("007", "", 0.0));
  EXPECT_FALSE(UasdcFileName("007", "123456", 0.0));
  EXPECT_FALSE(UasdcFileName("007", "a_b", 0.0));
  EXPECT_FALSE(UasdcFileName("007", "00001", std::nan("")));
  EXPECT_FALSE(UasdcFileName("007", "00001", -1.0));
  EXPECT_FALSE(UasdcFileName("007", "00001", 1e12));
  const auto r = UasdcFileName("007", "a/b", 0.0);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(r.error().message.find("a/b"), std::string::npos);
}

}  // namespace
}  // namespace probecal::output
