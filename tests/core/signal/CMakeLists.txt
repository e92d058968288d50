# Tests of core/src/signal.
probecal_add_gtest(probecal_signal_tests
  SOURCES
    correlation_test.cpp
    decimation_test.cpp
    lag_test.cpp
    resample_test.cpp
    spectrum_test.cpp
    test_signals.cpp
  LIBS probecal::core probecal::test_support)
