# Tests of core/src/sim: the synthetic flight.
probecal_add_gtest(probecal_sim_tests
  SOURCES
    sim_files_test.cpp
    sim_kinematics_test.cpp
    sim_options_test.cpp
    sim_sensors_test.cpp
    sim_turbulence_test.cpp
  LIBS probecal::core)
target_compile_definitions(probecal_sim_tests PRIVATE
  PROBECAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
