# Boundary-layer statistics from the corrected wind (paper 001 section 3): loiter levels and
# profile slabs, Reynolds stresses in the mean-wind frame, spectra, length scales.
target_sources(probecal_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/levels.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/level_statistics.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/flight_profile.cpp
)
