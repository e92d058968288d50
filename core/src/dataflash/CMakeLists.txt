# ArduPilot DataFlash: reader (framing pass + decoding pass), GPS time, autopilot extraction,
# writer and the ArduPlane-like encoder.
target_sources(probecal_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/autopilot.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/encode_autopilot.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/format_chars.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gps_time.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/reader.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/reader_framing.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/writer.cpp)
