# The flight configuration and the processing pipeline (logs -> aligned streams -> wind).
target_sources(probecal_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/flight_config.cpp
)
