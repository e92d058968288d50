// tcp: backend. getaddrinfo, then a non-blocking connect to each address in turn within one
// connect deadline; TCP_NODELAY (devices answer short commands); send with MSG_NOSIGNAL so a
// closed peer is an error value, never a SIGPIPE.
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "backends.hpp"
#include "fd_io.hpp"

namespace probecal::traverse::detail {
namespace {

class TcpTransport final : public FdTransport {
 public:
  using FdTransport::FdTransport;

  void DiscardInput() override {
    std::uint8_t scratch[4096];
    // Stops at "nothing more now"; a closed peer is left for the next Read to report.
    while (fd() >= 0 && ::recv(fd(), scratch, sizeof scratch, MSG_DONTWAIT) > 0) {
    }
  }

 private:
  ssize_t WriteSome(const std::uint8_t* data, std::size_t size) override {
    return ::send(fd(), data, size, MSG_NOSIGNAL | MSG_DONTWAIT);
  }
};

// One connection attempt; returns the connected socket or -1 with `err` set (ETIMEDOUT when
// the deadline passed).
int ConnectOne(const addrinfo& address, std::chrono::steady_clock::time_point deadline, int& err) {
  int fd = ::socket(address.ai_family, address.ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC,
                    address.ai_protocol);
  if (fd < 0) {
    err = errno;
    return -1;
  }
  if (::connect(fd, address.ai_addr, address.ai_addrlen) == 0) return fd;
  if (errno != EINPROGRESS) {
    err = errno;
    CloseFd(fd);
    return -1;
  }
  const int revents = PollOne(fd, POLLOUT, Remaining(deadline));
  if (revents <= 0) {
    err = revents == 0 ? ETIMEDOUT : errno;
    CloseFd(fd);
    return -1;
  }
  int so_error = 0;
  socklen_t length = sizeof so_error;
  if (::getsockopt(fd, SOL_SOCKET, SO_ERROR, &so_error, &length) != 0) so_error = errno;
  if (so_error != 0) {
    err = so_error;
    CloseFd(fd);
    return -1;
  }
  return fd;
}

}  // namespace

Result<std::unique_ptr<Transport>> OpenTcp(const std::string& port, const std::string& host,
                                           std::uint16_t tcp_port, Milliseconds connect_timeout) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_NUMERICSERV;
  addrinfo* addresses = nullptr;
  const std::string service = std::to_string(tcp_port);
  const int gai = ::getaddrinfo(host.c_str(), service.c_str(), &hints, &addresses);
  if (gai != 0) {
    return PortError(port, "cannot resolve host '" + host + "': " + ::gai_strerror(gai));
  }
  const auto deadline = std::chrono::steady_clock::now() + connect_timeout;
  int err = ECONNREFUSED;
  int fd = -1;
  for (const addrinfo* a = addresses; a != nullptr && fd < 0; a = a->ai_next) {
    fd = ConnectOne(*a, deadline, err);
    if (err == ETIMEDOUT) break;
  }
  ::freeaddrinfo(addresses);
  if (fd < 0) {
    if (err == ETIMEDOUT) {
      return PortError(
          port, "connect timed out after " + std::to_string(connect_timeout.count()) + " ms");
    }
    if (err == ECONNREFUSED) return PortError(port, "connection refused (is the device on?)");
    return SystemError(port, "cannot connect", err);
  }
  const int on = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &on, sizeof on);
  return std::make_unique<TcpTransport>(port, fd);
}

}  // namespace probecal::traverse::detail
