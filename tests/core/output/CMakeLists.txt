# Tests of core/src/output: the wind NetCDF and CSV files. They read files back with libnetcdf
# directly, so they link it too.
find_package(PkgConfig REQUIRED)
pkg_check_modules(NETCDF_TESTS REQUIRED IMPORTED_TARGET netcdf)
probecal_add_gtest(probecal_output_tests
  SOURCES
    uasdc_name_test.cpp
    wind_csv_test.cpp
    wind_netcdf_read_test.cpp
    wind_netcdf_test.cpp
    wind_test_series.cpp
    wmo_sample_test.cpp
  LIBS probecal::core probecal::test_support PkgConfig::NETCDF_TESTS)
