// serial: backend, the production path for USB and RS-232 ports, on libserialport (Debian 12
// ships 0.1.1). Line settings and writes go through libserialport; reads wait in poll() on the
// port's descriptor, because 0.1.1's sp_wait timeout is broken (REFERENCE 0.2) and because poll
// also reports the hang-up of an unplugged USB adapter. Exclusivity is flock() on that
// descriptor (0.1.1 has no exclusive open). libserialport 0.1.1 cannot open pseudo-terminals;
// that failure is detected and the message points to "tty:".
#include <libserialport.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>

#include "backends.hpp"
#include "fd_io.hpp"

namespace probecal::traverse {
namespace detail {
namespace {

// Slave sides of pseudo-terminals by Linux character-device major: 136-143 UNIX98 (/dev/pts/N),
// 3 legacy BSD (/dev/ttyp0).
bool IsPseudoTerminal(const std::string& device) {
  struct stat st {};
  if (::stat(device.c_str(), &st) != 0 || !S_ISCHR(st.st_mode)) return false;
  const unsigned dev_major = major(st.st_rdev);
  return (dev_major >= 136 && dev_major <= 143) || dev_major == 3;
}

std::unexpected<Error> PseudoTerminalError(const std::string& port, const std::string& device) {
  return PortError(port,
                   "cannot open: libserialport cannot open pseudo-terminals (Debian's 0.1.1 needs "
                   "/sys/class/tty/<name> and a modem-control ioctl that ptys lack); open it "
                   "as \"tty:" +
                       device + "\" instead");
}

// The OS error behind the last SP_ERR_FAIL, as errno and text.
std::string LastSpError(int* code = nullptr) {
  if (code != nullptr) *code = sp_last_error_code();
  char* text = sp_last_error_message();
  std::string message = text != nullptr ? text : "unknown error";
  sp_free_error_message(text);
  return message;
}

std::string Describe(sp_return result) {
  switch (result) {
    case SP_ERR_FAIL:
      return LastSpError();
    case SP_ERR_ARG:
      return "invalid argument";
    case SP_ERR_MEM:
      return "out of memory";
    case SP_ERR_SUPP:
      return "not supported by the port";
    default:
      return "unknown error " + std::to_string(static_cast<int>(result));
  }
}

class SerialTransport final : public Transport {
 public:
  SerialTransport(std::string port, sp_port* handle) : port_(std::move(port)), sp_(handle) {}
  ~SerialTransport() override {
    Close();
    if (sp_ != nullptr) sp_free_port(sp_);
  }
  SerialTransport(const SerialTransport&) = delete;
  SerialTransport& operator=(const SerialTransport&) = delete;

  Status OpenAndConfigure(const std::string& device, const SerialSettings& settings);
  Status Write(std::span<const std::uint8_t> bytes, Milliseconds timeout) override;
  Result<std::size_t> Read(std::span<std::uint8_t> buffer, Milliseconds timeout) override;
  void DiscardInput() override {
    if (fd_ >= 0) sp_flush(sp_, SP_BUF_INPUT);
  }
  void Close() override {
    if (fd_ >= 0) sp_close(sp_);  // closing the descriptor also releases the flock
    fd_ = -1;
  }
  [[nodiscard]] const std::string& port() const override { return port_; }

 private:
  Status Setting(sp_return result, const std::string& what) {
    if (result == SP_OK) return {};
    return PortError(port_, "cannot set " + what + ": " + Describe(result));
  }
  std::unexpected<Error> OsError(const std::string& what) {
    int code = 0;
    const std::string text = LastSpError(&code);
    if (IsDisconnectErrno(code)) return DisconnectedError(port_, text);
    return PortError(port_, what + ": " + text);
  }

  std::string port_;
  sp_port* sp_;
  int fd_ = -1;
};

Status SerialTransport::OpenAndConfigure(const std::string& device,
                                         const SerialSettings& settings) {
  const sp_return opened = sp_open(sp_, SP_MODE_READ_WRITE);
  if (opened != SP_OK) {
    if (IsPseudoTerminal(device)) return PseudoTerminalError(port_, device);
    if (opened == SP_ERR_FAIL) {
      const int code = sp_last_error_code();
      if (code == ENOENT || code == EACCES || code == EBUSY) return OpenErrnoError(port_, code);
    }
    return PortError(port_, "cannot open: " + Describe(opened));
  }
  int fd = -1;
  if (sp_get_port_handle(sp_, &fd) != SP_OK || fd < 0) {
    sp_close(sp_);
    return PortError(port_, "cannot get the port's descriptor");
  }
  fd_ = fd;
  if (settings.exclusive && ::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    Close();
    if (err == EWOULDBLOCK) return BusyError(port_);
    return SystemError(port_, "cannot lock", err);
  }
  const sp_parity parity = settings.parity == 'E'   ? SP_PARITY_EVEN
                           : settings.parity == 'O' ? SP_PARITY_ODD
                                                    : SP_PARITY_NONE;
  const Status steps[] = {
      Setting(sp_set_baudrate(sp_, settings.baud), "baud " + std::to_string(settings.baud)),
      Setting(sp_set_bits(sp_, settings.data_bits), "data bits"),
      Setting(sp_set_parity(sp_, parity), "parity"),
      Setting(sp_set_stopbits(sp_, settings.stop_bits), "stop bits"),
      Setting(sp_set_flowcontrol(sp_, SP_FLOWCONTROL_NONE), "flow control"),
  };
  for (const Status& step : steps) {
    if (!step) {
      Close();
      return step;
    }
  }
  sp_flush(sp_, SP_BUF_BOTH);
  return {};
}

Status SerialTransport::Write(std::span<const std::uint8_t> bytes, Milliseconds timeout) {
  if (fd_ < 0) return PortError(port_, "write on a closed transport");
  if (bytes.empty()) return {};
  // sp_blocking_write treats 0 ms as "no timeout": the shortest bounded wait is 1 ms.
  const auto wait_ms = static_cast<unsigned>(
      std::clamp<std::int64_t>(timeout.count(), 1, std::numeric_limits<int>::max()));
  const int written = sp_blocking_write(sp_, bytes.data(), bytes.size(), wait_ms);
  if (written < 0) {
    if (written == SP_ERR_FAIL) return OsError("write");
    return PortError(port_, "write: " + Describe(static_cast<sp_return>(written)));
  }
  if (static_cast<std::size_t>(written) < bytes.size()) {
    return PortError(port_, "write timed out after " + std::to_string(timeout.count()) + " ms (" +
                                std::to_string(written) + " of " + std::to_string(bytes.size()) +
                                " bytes accepted)");
  }
  return {};
}

Result<std::size_t> SerialTransport::Read(std::span<std::uint8_t> buffer, Milliseconds timeout) {
  if (fd_ < 0) return PortError(port_, "read on a closed transport");
  const auto deadline = std::chrono::steady_clock::now() + std::max(timeout, Milliseconds{0});
  for (;;) {
    int revents = 0;
    if (sp_input_waiting(sp_) <= 0) {
      revents = PollOne(fd_, POLLIN, Remaining(deadline));
      if (revents < 0) return SystemError(port_, "poll", errno);
      if (revents == 0) return std::size_t{0};
    }
    const bool hang_up = (revents & (POLLHUP | POLLERR | POLLNVAL)) != 0;
    if (buffer.empty()) {
      if (hang_up) return DisconnectedError(port_, "hang-up");
      return std::size_t{0};
    }
    const int n = sp_nonblocking_read(sp_, buffer.data(), buffer.size());
    if (n > 0) return static_cast<std::size_t>(n);
    if (n < 0) {
      if (n == SP_ERR_FAIL) return OsError("read");
      return PortError(port_, "read: " + Describe(static_cast<sp_return>(n)));
    }
    // Readable but nothing read: end of file on a hung-up line, or a spurious wake-up.
    if (hang_up) return DisconnectedError(port_, "hang-up");
    if (std::chrono::steady_clock::now() >= deadline) return std::size_t{0};
  }
}

}  // namespace

Result<std::unique_ptr<Transport>> OpenSerial(const std::string& port, const std::string& device,
                                              const SerialSettings& settings) {
  sp_port* handle = nullptr;
  const sp_return found = sp_get_port_by_name(device.c_str(), &handle);
  if (found != SP_OK) {
    struct stat st {};
    if (::stat(device.c_str(), &st) != 0) return OpenErrnoError(port, errno);
    if (IsPseudoTerminal(device)) return PseudoTerminalError(port, device);
    if (found == SP_ERR_FAIL) return PortError(port, "cannot open: " + LastSpError());
    return PortError(port,
                     "cannot open: libserialport does not know it as a serial port (no "
                     "/sys/class/tty entry); if it is a terminal, try \"tty:" +
                         device + "\"");
  }
  auto transport = std::make_unique<SerialTransport>(port, handle);
  if (auto opened = transport->OpenAndConfigure(device, settings); !opened) {
    return std::unexpected(opened.error());
  }
  return transport;
}

}  // namespace detail

Result<std::vector<SerialPortInfo>> ListSerialPorts() {
  sp_port** list = nullptr;
  const sp_return listed = sp_list_ports(&list);
  if (listed != SP_OK) {
    int code = 0;
    const std::string text = listed == SP_ERR_FAIL ? detail::LastSpError(&code) : "";
    // No /sys/class/tty (a minimal container): no serial ports, not a failure.
    if (listed == SP_ERR_FAIL && code == ENOENT) return std::vector<SerialPortInfo>{};
    return MakeError(ErrorCode::kIo, "cannot list serial ports: " +
                                         (text.empty() ? detail::Describe(listed) : text));
  }
  std::vector<SerialPortInfo> ports;
  for (sp_port** p = list; *p != nullptr; ++p) {
    SerialPortInfo info;
    const char* name = sp_get_port_name(*p);
    const char* description = sp_get_port_description(*p);
    info.port = std::string("serial:") + (name != nullptr ? name : "");
    info.description = description != nullptr ? description : "";
    switch (sp_get_port_transport(*p)) {
      case SP_TRANSPORT_USB:
        info.transport = "usb";
        break;
      case SP_TRANSPORT_BLUETOOTH:
        info.transport = "bluetooth";
        break;
      default:
        info.transport = "native";
        break;
    }
    ports.push_back(std::move(info));
  }
  sp_free_port_list(list);
  return ports;
}

}  // namespace probecal::traverse
