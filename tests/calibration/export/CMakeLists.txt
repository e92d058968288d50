# Export formats (CSV, MATLAB .mat) and the comparison of calibration versions. The .mat tests
# also read the files with matio directly, as a MATLAB user's script would see them.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
probecal_add_gtest(probecal_export_tests
  SOURCES
    calibration_csv_test.cpp
    calibration_mat_test.cpp
    calibration_compare_test.cpp
  LIBS probecal::calibration probecal::core PkgConfig::MATIO)
