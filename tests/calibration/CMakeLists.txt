probecal_add_gtest(probecal_calibration_tests
  SOURCES
    calibration_file_test.cpp
    calibration_uncertainty_test.cpp
    fit_outliers_test.cpp
    fit_test.cpp
    model_calibration_test.cpp
    pcf_reader_test.cpp
    pressure_table_test.cpp
  LIBS probecal::calibration probecal::core)

add_subdirectory(store)
add_subdirectory(export)
add_subdirectory(sweep)
