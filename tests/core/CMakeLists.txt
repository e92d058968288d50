probecal_add_gtest(probecal_core_tests
  SOURCES
    apply_calibration_test.cpp
    apply_speeds_test.cpp
    atmosphere_test.cpp
    coefficients_test.cpp
    delimited_text_test.cpp
    file_io_test.cpp
    flow_angles_test.cpp
    hemisphere_probe_test.cpp
    local_surface_test.cpp
    probe_calibration_test.cpp
    statistics_test.cpp
    step_response_fit_test.cpp
    surface_fit_test.cpp
    units_test.cpp
    validation_test.cpp
  LIBS probecal::core probecal::test_support)
