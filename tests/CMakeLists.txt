# Test suites, one executable per library (plus the command-line tests), and the benchmarks.
include(GoogleTest)

set(PROBECAL_TEST_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")

# probecal_add_gtest(<name> SOURCES ... LIBS ...)
function(probecal_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    PROBECAL_TEST_DATA_DIR="${PROBECAL_TEST_DATA_DIR}")
  probecal_target_defaults(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(support)
add_subdirectory(core)
add_subdirectory(traverse)
add_subdirectory(calibration)
add_subdirectory(flight)
add_subdirectory(app)
add_subdirectory(bad_input)
add_subdirectory(ui)
if(PROBECAL_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
if(PROBECAL_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
  # The independent flight generator (issue 24): written without the project's simulator, run by
  # the flight-chain study as held-out material (tests/independent/README.md).
  add_subdirectory(independent)
endif()
