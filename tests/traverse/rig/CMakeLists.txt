# tests of traverse/src/rig
probecal_add_gtest(probecal_rig_tests
  SOURCES
    pitch_yaw_traverse_test.cpp
    probe_in_tunnel_test.cpp
    traverse_kinematics_test.cpp
  LIBS probecal::traverse probecal::core)
