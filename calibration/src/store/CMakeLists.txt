# The SQLite probe library (probe_store.hpp, pcf_import.hpp). The schema is a series of
# migrations in resources/sql/NNN_what.sql; they are embedded into the library as a generated
# source (schema_sql.cpp in the build folder). Adding or editing a .sql file re-runs CMake
# (CONFIGURE_DEPENDS), which checks the numbering is 001, 002, ... without gaps.
find_package(SQLite3 REQUIRED)

set(_probecal_sql_dir "${PROJECT_SOURCE_DIR}/resources/sql")
file(GLOB _probecal_sql_files CONFIGURE_DEPENDS "${_probecal_sql_dir}/*.sql")
list(SORT _probecal_sql_files)

set(PROBECAL_MIGRATION_ENTRIES "")
set(_probecal_expected 1)
foreach(_file IN LISTS _probecal_sql_files)
  get_filename_component(_name "${_file}" NAME)
  if(NOT _name MATCHES "^([0-9][0-9][0-9])_[A-Za-z0-9_]+\\.sql$")
    message(FATAL_ERROR "${_file}: migration files are named NNN_what.sql")
  endif()
  math(EXPR _version "${CMAKE_MATCH_1}")
  if(NOT _version EQUAL _probecal_expected)
    message(FATAL_ERROR "${_file}: expected migration ${_probecal_expected} here "
                        "(migrations are numbered 001, 002, ... without gaps)")
  endif()
  file(READ "${_file}" _sql)
  string(FIND "${_sql}" ")probecal_sql\"" _clash)
  if(NOT _clash EQUAL -1)
    message(FATAL_ERROR "${_file}: contains the raw-string delimiter )probecal_sql\"")
  endif()
  string(APPEND PROBECAL_MIGRATION_ENTRIES
         "    {${_version}, \"${_name}\", R\"probecal_sql(${_sql})probecal_sql\",\n"
         "     \"PRAGMA user_version = ${_version}\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_file}")
  math(EXPR _probecal_expected "${_probecal_expected} + 1")
endforeach()
if(_probecal_expected EQUAL 1)
  message(FATAL_ERROR "no schema migrations in ${_probecal_sql_dir}")
endif()

set(PROBECAL_STORE_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
configure_file(schema_sql.cpp.in "${CMAKE_CURRENT_BINARY_DIR}/schema_sql.cpp" @ONLY)

target_sources(probecal_calibration PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/db.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/migrations.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/probe_store.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sweeps.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/points.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/raw_codec.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/calibrations.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/aircraft_biases.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/pcf_import.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sha256.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/store_common.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/schema_sql.cpp)
target_link_libraries(probecal_calibration PRIVATE SQLite::SQLite3)
