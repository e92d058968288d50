probecal_add_gtest(probecal_flight_tests
  SOURCES
    flight_config_test.cpp
  LIBS probecal::core probecal::test_support)
