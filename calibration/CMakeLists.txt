# probecal::calibration: from calibration data to a versioned probe calibration. Readers of
# wind-tunnel files (Aeroprobe PCF), fit orchestration and validation, calibration files (JSON),
# and the tabular pressure input of `probecal apply`; calibration sweeps on the rig, the SQLite
# probe library, and the export formats of the flight pipeline.
add_library(probecal_calibration
  src/calibration_points.cpp
  src/calibration_uncertainty.cpp
  src/fit.cpp
  src/fit_speed.cpp
  src/model_calibration.cpp
  src/synthetic_flight_files.cpp
  src/calibration_file_read.cpp
  src/calibration_file_write.cpp
  src/pcf_reader.cpp
  src/pressure_table.cpp
  src/report_json.cpp
  src/survey.cpp
  src/library_fit.cpp
  src/calibration_report.cpp
  src/flight_analysis.cpp
)
add_library(probecal::calibration ALIAS probecal_calibration)
target_include_directories(probecal_calibration PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(probecal_calibration
  PUBLIC probecal::traverse probecal::core
  PRIVATE nlohmann_json::nlohmann_json)
probecal_target_defaults(probecal_calibration)

# Areas with their own sources (and their own dependencies).
add_subdirectory(src/store)   # SQLite probe library
add_subdirectory(src/export)  # CSV / MATLAB export and import, version comparison
add_subdirectory(src/sweep)   # sweep plans, runner, reduction
add_subdirectory(src/session) # the rig on its device thread (GUI), sweep setup
