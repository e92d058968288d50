# Tests of core/src/instruments: VN-300 packets and streams, VN ASCII, iMet-XQ, probe DAQ CSV,
# sonic CSV, and the robustness of every reader against damaged and wrong input.
probecal_add_gtest(probecal_instruments_tests
  SOURCES
    imet_xq_test.cpp
    probe_daq_test.cpp
    robustness_test.cpp
    sonic_test.cpp
    vn300_packet_test.cpp
    vn300_stream_test.cpp
    vn_ascii_test.cpp
  LIBS probecal::core probecal::test_support)
