# Tests of core/src/dataflash: real ArduPlane 4.0.8 / 4.2.3 logs (tests/data/flight/ardupilot),
# writer round trips, legacy and 4.7 layouts, robustness.
probecal_add_gtest(probecal_dataflash_tests
  SOURCES
    dataflash_test_util.cpp
    reader_real_logs_test.cpp
    reader_robustness_test.cpp
    writer_test.cpp
    layouts_test.cpp
  LIBS probecal::core)
