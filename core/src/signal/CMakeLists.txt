# Signal tools: integral time scales, cubic resampling, anti-aliased decimation (Kaiser FIR), lag estimation by
# cross-correlation and Welch spectra. FFTW3 (double precision) stays private to the library.
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
target_sources(probecal_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/correlation.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/decimation.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fftw_plan.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fir_design.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/lag.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/resample.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/spectrum.cpp)
target_link_libraries(probecal_core PRIVATE PkgConfig::FFTW3)
