# Tests of core/src/ulog: the reader on the real PX4 logs of tests/data/flight/px4, its recovery
# on damaged bytes, and the autopilot series.
probecal_add_gtest(probecal_ulog_tests
  SOURCES
    ulog_autopilot_test.cpp
    ulog_reader_test.cpp
    ulog_robustness_test.cpp
    ulog_synthetic_test.cpp
  LIBS probecal::core probecal::test_support)
