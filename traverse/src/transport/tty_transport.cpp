// tty: backend. POSIX open/termios/poll on any terminal device, including the slave side of a
// pseudo-terminal (which Debian's libserialport 0.1.1 refuses, REFERENCE 0.2). Raw mode, no flow
// control, non-blocking descriptor; every read and write waits in poll() with its timeout.
#include <fcntl.h>
#include <sys/file.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>

#include "backends.hpp"
#include "fd_io.hpp"

namespace probecal::traverse::detail {
namespace {

class TtyTransport final : public FdTransport {
 public:
  using FdTransport::FdTransport;
  void DiscardInput() override {
    if (fd() >= 0) ::tcflush(fd(), TCIFLUSH);
  }

 private:
  ssize_t WriteSome(const std::uint8_t* data, std::size_t size) override {
    return ::write(fd(), data, size);
  }
};

speed_t TermiosSpeed(int baud) {
  switch (baud) {
    case 1200:
      return B1200;
    case 1800:
      return B1800;
    case 2400:
      return B2400;
    case 4800:
      return B4800;
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 500000:
      return B500000;
    case 576000:
      return B576000;
    case 921600:
      return B921600;
    default:
      return B0;
  }
}

tcflag_t CharacterSize(int data_bits) {
  switch (data_bits) {
    case 5:
      return CS5;
    case 6:
      return CS6;
    case 7:
      return CS7;
    default:
      return CS8;
  }
}

}  // namespace

Result<std::unique_ptr<Transport>> OpenTty(const std::string& port, const std::string& device,
                                           const SerialSettings& settings) {
  int fd = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return OpenErrnoError(port, errno);
  // From here on the transport owns the descriptor and closes it on every error path.
  auto transport = std::make_unique<TtyTransport>(port, fd);
  if (settings.exclusive && ::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    if (errno == EWOULDBLOCK) return BusyError(port);
    return SystemError(port, "cannot lock", errno);
  }
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0) {
    if (errno == ENOTTY) return PortError(port, "not a terminal device");
    return SystemError(port, "cannot read terminal settings", errno);
  }
  ::cfmakeraw(&tio);  // also VMIN = 1, VTIME = 0: a read of 0 bytes then means end of file
  const speed_t speed = TermiosSpeed(settings.baud);
  ::cfsetispeed(&tio, speed);
  ::cfsetospeed(&tio, speed);
  tio.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | PARODD | CSTOPB | CRTSCTS);
  tio.c_cflag |= CharacterSize(settings.data_bits) | CLOCAL | CREAD;
  if (settings.parity != 'N') {
    tio.c_cflag |= PARENB;
    if (settings.parity == 'O') tio.c_cflag |= PARODD;
    tio.c_iflag |= INPCK;
  }
  if (settings.stop_bits == 2) tio.c_cflag |= CSTOPB;
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  if (::tcsetattr(fd, TCSANOW, &tio) != 0) {
    return SystemError(port, "cannot apply terminal settings", errno);
  }
  // Bytes that arrived before the open are stale (a real UART would not have received them).
  ::tcflush(fd, TCIOFLUSH);
  return transport;
}

}  // namespace probecal::traverse::detail
