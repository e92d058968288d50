# tests of traverse/src/grbl: codec transcripts, the simulated Grbl, and the driver against the
# simulator in memory and over a real pseudo-terminal (ServeOnPty + "tty:")
probecal_add_gtest(probecal_grbl_tests
  SOURCES
    grbl_codec_test.cpp
    grbl_device_test.cpp
    grbl_controller_test.cpp
    grbl_fault_test.cpp
  LIBS probecal::traverse probecal::core)
