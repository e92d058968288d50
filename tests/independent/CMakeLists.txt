# SPDX-License-Identifier: GPL-3.0-or-later
# Independent synthetic-flight generator (standalone; not part of the main build).
cmake_minimum_required(VERSION 3.20)
project(independent_flight LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_executable(probecal_independent_flight
  main.cpp
  scenario.cpp
  turbulence.cpp
  aircraft.cpp
  probe.cpp
  autopilot_log.cpp
  ins_vn300.cpp
  text_outputs.cpp)
target_link_libraries(probecal_independent_flight PRIVATE Eigen3::Eigen)
target_compile_options(probecal_independent_flight PRIVATE -Wall -Wextra -Wpedantic -Wno-restrict)
