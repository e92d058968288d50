# Rotations (3-2-1 attitude, probe mounting, body rates from Euler rates) and the wind equation.
target_sources(probecal_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/rotations.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/wind.cpp)
