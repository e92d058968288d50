# probecal::core: plain C++ on Eigen. Units, flow-angle conventions, probe coefficients, surface
# fits, calibration apply, air properties and validation statistics. No Qt, SQLite or devices.
add_library(probecal_core
  src/apply_calibration.cpp
  src/atmosphere.cpp
  src/thermodynamics.cpp
  src/clock.cpp
  src/coefficients.cpp
  src/delimited_text.cpp
  src/error.cpp
  src/file_io.cpp
  src/file_buffer.cpp
  src/temporary_files.cpp
  src/flow_angles.cpp
  src/local_surface.cpp
  src/polynomial_surface.cpp
  src/potential_flow_probe.cpp
  src/probe.cpp
  src/probe_calibration.cpp
  src/speed_evaluator.cpp
  src/statistics.cpp
  src/step_response_file.cpp
  src/step_response_fit.cpp
  src/step_response_guess.cpp
  src/step_response_model.cpp
  src/surface_fit.cpp
  src/text_format.cpp
  src/units.cpp
  src/validation.cpp
)
add_library(probecal::core ALIAS probecal_core)
target_include_directories(probecal_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_features(probecal_core PUBLIC cxx_std_23)
# Eigen types appear in public headers (surface samples, cross-validation tables), nlohmann
# types in json_reader.hpp.
target_link_libraries(probecal_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
# Ceres (the step-response fit) stays out of the public headers.
find_package(Ceres REQUIRED)
target_link_libraries(probecal_core PRIVATE Ceres::ceres)
probecal_target_defaults(probecal_core)

# The flight side: log readers and writers, signal tools, the wind, file outputs, a synthetic
# flight. Each area lists its own sources and private dependencies (FFTW, libnetcdf).
find_package(PkgConfig REQUIRED)
add_subdirectory(src/logs)         # format-neutral FlightLog: summary and merged CSV export
add_subdirectory(src/dataflash)    # ArduPilot DataFlash .bin reader and writer
add_subdirectory(src/ulog)         # PX4 ULog reader
add_subdirectory(src/instruments)  # VN-300 binary packets, iMet-XQ, probe DAQ and sonic CSV
add_subdirectory(src/signal)       # resampling, anti-aliased decimation, lags, spectra (FFTW)
add_subdirectory(src/wind)         # rotations and the wind equation (paper 001 Eq. 12)
add_subdirectory(src/output)       # CF-1.8 NetCDF (libnetcdf) and CSV wind files
add_subdirectory(src/sim)          # the synthetic flight
add_subdirectory(src/flight)       # flight configuration and the processing pipeline
add_subdirectory(src/bias)         # the in-flight bias correction (paper 000)
add_subdirectory(src/profile)      # loiter levels and boundary-layer statistics (paper 001 sec. 3)
