# The flight configuration and the processing pipeline (logs -> aligned streams -> wind).
target_sources(probecal_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/flight_config.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/flight_load.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/flight_align.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/airspeed_tie.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/clock_ties.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/probe_clock.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/coarse_lag.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/reference_response.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/utc_tie.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/velocity_tie.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/flight_resample.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/flight_wind.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/log_file.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/truth_check.cpp
)
# The probe DAQ table is parsed on a second thread while the other streams are read.
find_package(Threads REQUIRED)
target_link_libraries(probecal_core PRIVATE Threads::Threads)
