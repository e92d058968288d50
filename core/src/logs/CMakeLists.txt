# The format-neutral FlightLog: lookups, summary (text and JSON) and the merged CSV export.
target_sources(probecal_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/flight_log.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/log_export.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/log_summary.cpp)
