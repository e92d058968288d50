# The in-flight bias correction of paper 000: the segment's wind as a function of the biases,
# the objectives, NLopt's Nelder-Mead stages and the joint Ceres solve with its covariance.
target_sources(probecal_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/bias_problem.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/objectives.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/staged.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/dt_stage.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/joint.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/residual_noise.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/bias_correction.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/evidence.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/segment.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/comparison.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/decisions.cpp
)
# nlopt.hpp wraps the C library inline; NLopt stays out of the public headers.
find_package(NLopt REQUIRED)
target_link_libraries(probecal_core PRIVATE NLopt::nlopt)
