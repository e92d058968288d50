# Tests of core/src/wind.
probecal_add_gtest(probecal_wind_tests
  SOURCES
    rotations_test.cpp
    wind_test.cpp
  LIBS probecal::core probecal::test_support)
