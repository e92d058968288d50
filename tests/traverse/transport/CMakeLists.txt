# tests of traverse/src/transport: port strings and settings, BufferedReader on a scripted
# transport, the tty: and tcp: backends against echo devices served on a pty and on TCP, the
# serial: (libserialport) error paths, and the Clock implementations.
probecal_add_gtest(probecal_transport_tests
  SOURCES
    buffered_reader_test.cpp
    clock_test.cpp
    port_string_test.cpp
    pty_transport_test.cpp
    served_device_test.cpp
    serial_transport_test.cpp
    tcp_transport_test.cpp
  LIBS probecal::traverse probecal::core)
