// Byte streams to devices. One interface, three backends chosen by the port string:
//   "serial:/dev/ttyUSB0"   libserialport, the production path for USB/RS-232 ports
//   "tty:/dev/pts/3"        POSIX open/termios/poll; also works on pseudo-terminals, which
//                           Debian's libserialport 0.1.1 refuses (REFERENCE 0.2)
//   "tcp:127.0.0.1:23"      a TCP connection (Ethernet scanners, simulators)
// Every read has a timeout; serial ports are opened exclusively (flock) so two programs cannot
// drive one traverse. Errors name the port string (Error::file) so messages read
// "tty:/dev/pts/3: no reply within 500 ms".
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "probecal/core/error.hpp"

namespace probecal::traverse {

using Milliseconds = std::chrono::milliseconds;

class Transport {
 public:
  virtual ~Transport() = default;
  // Writes every byte or fails; waits at most `timeout` (real time) for the device to accept.
  virtual Status Write(std::span<const std::uint8_t> bytes, Milliseconds timeout) = 0;
  // Reads what is available, up to buffer.size() bytes, waiting at most `timeout` (real time)
  // for the first byte. 0 bytes means the time ran out (not an error). A closed peer or a
  // vanished device is an Error (ErrorCode::kIo, message says "disconnected").
  virtual Result<std::size_t> Read(std::span<std::uint8_t> buffer, Milliseconds timeout) = 0;
  // Drops input received but not yet read.
  virtual void DiscardInput() = 0;
  virtual void Close() = 0;
  // The port string this transport was opened with.
  [[nodiscard]] virtual const std::string& port() const = 0;
};

struct SerialSettings {
  int baud = 9600;
  int data_bits = 8;
  char parity = 'N';  // 'N', 'E' or 'O'
  int stop_bits = 1;
  bool exclusive = true;  // flock(LOCK_EX | LOCK_NB) on the device

  [[nodiscard]] Status Validate() const;
};

// Opens the backend named by `port` (see above). `settings` apply to serial: and tty:.
// Checks a port name's form ("serial:<device>", "tty:<device>" or "tcp:<host>:<port>") without
// opening anything: configurations are checked when they are read, not at connect.
Status CheckPortName(std::string_view port);

Result<std::unique_ptr<Transport>> OpenTransport(std::string_view port,
                                                 const SerialSettings& settings = {});

struct SerialPortInfo {
  std::string port;         // "serial:/dev/ttyUSB0"
  std::string description;  // as libserialport reports it
  std::string transport;    // "native", "usb", "bluetooth"
};

// Serial ports the system has (libserialport enumeration).
Result<std::vector<SerialPortInfo>> ListSerialPorts();

// Line- and frame-oriented reading on top of a Transport, with its own buffer so bytes that
// arrive after a terminator are kept for the next call.
class BufferedReader {
 public:
  explicit BufferedReader(Transport& transport) : transport_(&transport) {}

  // Bytes up to and including the first of `terminators`, returned without it. Waits at most
  // `timeout` in total; an Error (kIo) names the port on timeout ("no reply within N ms") or
  // when more than `max_length` bytes arrive without a terminator.
  Result<std::string> ReadUntil(std::string_view terminators, Milliseconds timeout,
                                std::size_t max_length = 256);
  // Exactly n bytes, waiting at most `timeout` in total.
  Result<std::vector<std::uint8_t>> ReadExactly(std::size_t n, Milliseconds timeout);
  // Whatever arrives within `timeout` (possibly nothing), appended to the internal buffer, then
  // all buffered bytes handed out.
  Result<std::vector<std::uint8_t>> ReadAvailable(Milliseconds timeout);
  void Discard();
  [[nodiscard]] Transport& transport() { return *transport_; }

 private:
  Status Fill(Milliseconds timeout);
  Transport* transport_;
  std::vector<std::uint8_t> buffer_;
};

}  // namespace probecal::traverse
