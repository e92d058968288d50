# The synthetic flight: trajectory, wind field, airframe kinematics, sensors, truth and options.
target_sources(probecal_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/airframe.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/flight_config_json.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/flight_files.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/options.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/options_json.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sensors.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/simulate.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/trajectory.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/truth_csv.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/wind_field.cpp)
