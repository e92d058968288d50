# tests of traverse/src/rig
probecal_add_gtest(probecal_rig_tests
  SOURCES
    pitch_yaw_traverse_test.cpp
    probe_in_tunnel_test.cpp
    rig_config_test.cpp
    simulated_rig_test.cpp
    traverse_kinematics_test.cpp
  LIBS probecal::traverse probecal::core)
target_compile_definitions(probecal_rig_tests PRIVATE PROBECAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
