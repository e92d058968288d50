# tests of traverse/src/vxm: codec transcripts, simulator, driver (in-process and over a pty)
probecal_add_gtest(probecal_vxm_tests
  SOURCES
    vxm_codec_test.cpp
    vxm_device_test.cpp
    vxm_controller_test.cpp
    vxm_pty_test.cpp
  LIBS probecal::traverse probecal::core)
