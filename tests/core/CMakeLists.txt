probecal_add_gtest(probecal_core_tests
  SOURCES
    flow_angles_test.cpp
  LIBS probecal::core)
