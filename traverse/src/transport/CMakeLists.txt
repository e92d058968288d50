# sources of traverse/src/transport (owned by its area): the Transport backends (serial: on
# libserialport, tty: on termios, tcp:), BufferedReader, and the pty/TCP device servers.
target_sources(probecal_traverse PRIVATE
  buffered_reader.cpp
  device_server.cpp
  fd_io.cpp
  open_transport.cpp
  pty_server.cpp
  serial_transport.cpp
  tcp_server.cpp
  tcp_transport.cpp
  tty_transport.cpp
)
