probecal_add_gtest(probecal_flight_tests
  SOURCES
    clock_estimation_test.cpp
    flight_config_test.cpp
  LIBS probecal::core probecal::test_support)
