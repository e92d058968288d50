# Command-line tests: run the real `probecal` executable as a user would.
probecal_add_gtest(probecal_cli_tests
  SOURCES cli_test.cpp
  LIBS probecal::calibration probecal::core nlohmann_json::nlohmann_json)
target_compile_definitions(probecal_cli_tests PRIVATE PROBECAL_EXE="$<TARGET_FILE:probecal>")
add_dependencies(probecal_cli_tests probecal)

# Issue #2 acceptance 1 as a user runs it: the documented survey command over the fixtures.
add_test(NAME cli.survey_aeroprobe_fleet
  COMMAND probecal survey --pcf-dir ${PROBECAL_TEST_DATA_DIR}/calibration/aeroprobe-nasa-16328)
# Issue 21 acceptance 1: the default method (auto) gives a median alpha/beta RMSE <= 0.022 deg.
add_test(NAME cli.survey_auto_issue21
  COMMAND probecal survey --pcf-dir ${PROBECAL_TEST_DATA_DIR}/calibration/aeroprobe-nasa-16328
          --method auto --median-angle-limit 0.022)
# Issue #2 acceptance 3: M 0.10 + M 0.20 calibrations judged at M 0.15, median <= 0.06 deg.
add_test(NAME cli.survey_multispeed
  COMMAND probecal survey --pcf-dir ${PROBECAL_TEST_DATA_DIR}/calibration/aeroprobe-nasa-16328
          --train-mach 0.10,0.20 --test-mach 0.15 --median-angle-limit 0.06
          --median-q-limit 0.007)

# Issue #3: `probecal rig` and `probecal simulate-rig`.
probecal_add_gtest(probecal_rig_cli_tests
  SOURCES rig_cli_test.cpp
  LIBS probecal::traverse probecal::core nlohmann_json::nlohmann_json)
target_compile_definitions(probecal_rig_cli_tests PRIVATE PROBECAL_EXE="$<TARGET_FILE:probecal>"
                                                          PROBECAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(probecal_rig_cli_tests probecal)

# Frequency response of a pressure chain from a step test: `probecal step-response`.
probecal_add_gtest(probecal_step_response_cli_tests
  SOURCES step_response_cli_test.cpp
  LIBS probecal::core nlohmann_json::nlohmann_json)
target_compile_definitions(probecal_step_response_cli_tests PRIVATE
                           PROBECAL_EXE="$<TARGET_FILE:probecal>")
add_dependencies(probecal_step_response_cli_tests probecal)
# The simulator step test as documented (docs/frequency-response.md).
add_test(NAME cli.step_response_simulate
  COMMAND probecal step-response --simulate 60,0.35 --rate 5000 --noise 0.5 --seed 1)

# Issue #4 acceptance 1: SIGKILL at random moments and inside commits, resume, same calibration.
probecal_add_gtest(probecal_sweep_crash_tests
  SOURCES sweep_crash_test.cpp
  LIBS probecal::calibration probecal::core nlohmann_json::nlohmann_json)
target_compile_definitions(probecal_sweep_crash_tests PRIVATE PROBECAL_EXE="$<TARGET_FILE:probecal>"
                                                              PROBECAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(probecal_sweep_crash_tests probecal)

# Issue #4 acceptance 3 and 4 from the command line: versions, compare, export/import/apply.
probecal_add_gtest(probecal_library_cli_tests
  SOURCES library_cli_test.cpp
  LIBS probecal::core nlohmann_json::nlohmann_json)
target_compile_definitions(probecal_library_cli_tests PRIVATE PROBECAL_EXE="$<TARGET_FILE:probecal>")
add_dependencies(probecal_library_cli_tests probecal)

# Issue #5 as a user runs it: simulate-flight -> flight process -> NetCDF (ncdump), log info/export.
probecal_add_gtest(probecal_flight_cli_tests
  SOURCES flight_cli_test.cpp
  LIBS probecal::core nlohmann_json::nlohmann_json)
target_compile_definitions(probecal_flight_cli_tests PRIVATE PROBECAL_EXE="$<TARGET_FILE:probecal>"
                                                             PROBECAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(probecal_flight_cli_tests probecal)

# Issue #8: `probecal report calibration`, headless PDF.
probecal_add_gtest(probecal_report_cli_tests
  SOURCES report_cli_test.cpp
  LIBS probecal::core)
target_compile_definitions(probecal_report_cli_tests PRIVATE PROBECAL_EXE="$<TARGET_FILE:probecal>"
                                                             PROBECAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(probecal_report_cli_tests probecal)
