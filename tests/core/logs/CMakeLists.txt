# Tests of core/src/logs: FlightLog lookups, the summary and the merged CSV (hand-built logs of
# known content, and one real DataFlash log).
probecal_add_gtest(probecal_logs_tests
  SOURCES
    log_summary_test.cpp
    log_export_test.cpp
  LIBS probecal::core)
