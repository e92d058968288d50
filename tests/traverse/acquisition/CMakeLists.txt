# tests of traverse/src/acquisition: codecs, simulators, and the scanners against their simulators
# (in-process device transport, loopback TCP, pseudo-terminal), all on a VirtualClock.
probecal_add_gtest(probecal_acquisition_tests
  SOURCES
    dsa3217_codec_test.cpp
    dsa3217_scanner_test.cpp
    dsa3217_tcp_test.cpp
    streamer_codec_test.cpp
    streamer_scanner_test.cpp
  LIBS probecal::traverse probecal::core)
