# PX4 ULog reader (ulog_reader.hpp) and the autopilot series of a ULog (ulog_autopilot.hpp).
target_sources(probecal_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/ulog_apply.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ulog_autopilot.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ulog_checks.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ulog_format.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ulog_reader.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ulog_units.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ulog_values.cpp)
