# The flight pipeline end to end on synthetic flights (core + the calibration of the simulated
# probe, hence the calibration library).
probecal_add_gtest(probecal_flight_pipeline_tests
  SOURCES
    flight_pipeline_test.cpp
  LIBS probecal::calibration probecal::core)

# Issue 6: the in-flight bias correction on synthetic flights with injected biases.
probecal_add_gtest(probecal_bias_tests
  SOURCES
    bias_problem_test.cpp
    bias_correction_test.cpp
    bias_scenarios_test.cpp
    bias_evidence_test.cpp
  LIBS probecal::calibration probecal::core)

# Boundary-layer statistics (issue 7) on a synthetic stepped flight.
probecal_add_gtest(probecal_profile_tests
  SOURCES
    profile_test.cpp
  LIBS probecal::calibration probecal::core)

# Issue 24: scenario presets with the effects of real logs and one case of the flight chain,
# shared by the ctest suites (a few seeds) and the study command (tests/bench, many seeds).
add_library(probecal_flight_study STATIC flight_study.cpp)
target_include_directories(probecal_flight_study PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(probecal_flight_study PUBLIC probecal::calibration probecal::core)
probecal_target_defaults(probecal_flight_study)

# Issue 24 on a few seeds (the study command runs many).
probecal_add_gtest(probecal_flight_chain_tests
  SOURCES
    flight_chain_test.cpp
  LIBS probecal_flight_study)
