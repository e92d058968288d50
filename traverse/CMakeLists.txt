# probecal::traverse: the rig. Transports (libserialport, POSIX tty/pty, TCP), motion controllers
# (Velmex VXM, GRBL), pressure scanners (Scanivalve DSA3217, framed serial streamer), the axis and
# traverse layers with their safety rules, and a simulator for each device that speaks its real
# protocol. Plain C++: no Qt.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBSERIALPORT REQUIRED IMPORTED_TARGET libserialport)

add_library(probecal_traverse
  src/motion_controller.cpp
  src/pressure_scanner.cpp
)
add_library(probecal::traverse ALIAS probecal_traverse)
target_include_directories(probecal_traverse PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(probecal_traverse
  PUBLIC probecal::core
  PRIVATE PkgConfig::LIBSERIALPORT nlohmann_json::nlohmann_json util)
probecal_target_defaults(probecal_traverse)

# Each area adds its sources with target_sources(probecal_traverse PRIVATE ...).
add_subdirectory(src/transport)
add_subdirectory(src/vxm)
add_subdirectory(src/grbl)
add_subdirectory(src/acquisition)
add_subdirectory(src/rig)
