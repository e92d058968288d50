# probecal: five-hole-probe calibration workstation and UAS wind pipeline.
# One library target per folder; dependencies go one way: core <- traverse <- calibration <- ui <- app.
cmake_minimum_required(VERSION 3.25)
project(probecal VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Five-hole probe calibration and UAS wind processing")

set(CMAKE_CXX_STANDARD 23)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(PROBECAL_BUILD_TESTS "Build the GoogleTest suites" ON)
option(PROBECAL_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(PROBECAL_BUILD_FUZZERS "Build the libFuzzer targets (clang; see docs/fuzzing.md)" OFF)
set(PROBECAL_SANITIZERS "" CACHE STRING
    "Semicolon-separated sanitizers for every target, e.g. address;undefined")

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(ProbecalTargetDefaults)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Widgets PrintSupport Concurrent Test)
find_package(QCustomPlotQt6 REQUIRED)

add_subdirectory(core)
add_subdirectory(traverse)
add_subdirectory(calibration)
add_subdirectory(ui)
add_subdirectory(app)

if(PROBECAL_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
