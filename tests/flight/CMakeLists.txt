# The flight pipeline end to end on synthetic flights (core + the calibration of the simulated
# probe, hence the calibration library).
probecal_add_gtest(probecal_flight_pipeline_tests
  SOURCES
    flight_pipeline_test.cpp
  LIBS probecal::calibration probecal::core)
