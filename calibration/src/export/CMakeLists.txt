# Export formats for the flight pipeline (CSV coefficient tables, MATLAB .mat through matio) and
# the comparison of two calibration versions (docs/export-formats.md).
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)

target_sources(probecal_calibration PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/csv_table.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/calibration_csv_write.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/calibration_csv_read.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/calibration_csv_read_reports.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mat_support.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/calibration_mat_write.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/calibration_mat_read.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/calibration_mat_read_reports.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/calibration_compare.cpp
)
target_link_libraries(probecal_calibration PRIVATE PkgConfig::MATIO)
