# The wind product files: CF-1.8 / WMO UASDC NetCDF through libnetcdf, and CSV.
pkg_check_modules(NETCDF REQUIRED IMPORTED_TARGET netcdf)
target_sources(probecal_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/wind_csv.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/wind_netcdf_reader.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/wind_netcdf_writer.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/wind_series_check.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/wind_time.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/wind_variables.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/profile_netcdf_writer.cpp)
target_link_libraries(probecal_core PRIVATE PkgConfig::NETCDF)
