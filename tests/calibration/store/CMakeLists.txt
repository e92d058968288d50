# The SQLite probe library: opening and migrations, sweeps and points, calibration versions,
# PCF import. The tests also open the databases with plain sqlite3 to check and tamper.
find_package(SQLite3 REQUIRED)
probecal_add_gtest(probecal_store_tests
  SOURCES
    open_test.cpp
    sweeps_test.cpp
    calibrations_test.cpp
    pcf_import_test.cpp
    crash_test.cpp
    aircraft_biases_test.cpp
  LIBS probecal::calibration probecal::core SQLite::SQLite3 nlohmann_json::nlohmann_json)
