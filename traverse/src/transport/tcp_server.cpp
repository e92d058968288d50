// ServeOnTcp: the device behind a loopback TCP listener, one client at a time (further clients
// wait in the listen backlog until the current one leaves). A client that closes, or an injected
// disconnect (WantsDisconnect: the server closes the connection), calls device->Disconnected
// and the server accepts the next client. Stop() closes the listener: later connects are
// refused.
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <arpa/inet.h>

#include <cerrno>

#include "device_server.hpp"
#include "fd_io.hpp"

namespace probecal::traverse {
namespace detail {
namespace {

constexpr int kListenBacklog = 4;

class TcpServer final : public DeviceServerBase {
 public:
  using DeviceServerBase::DeviceServerBase;
  ~TcpServer() override {
    Stop();
    CloseFd(client_);
    CloseFd(listener_);
  }
  TcpServer(const TcpServer&) = delete;
  TcpServer& operator=(const TcpServer&) = delete;

  Status Open(std::uint16_t port);

 private:
  void Serve(std::stop_token stop) override;
  // The device learns of the disconnect before the driver can see it.
  void DropClient(std::vector<std::uint8_t>& pending) {
    DeviceDisconnected();
    {
      std::lock_guard input(input_mutex());
      SetInputFd(-1);
    }
    CloseFd(client_);
    pending.clear();
  }

  int listener_ = -1;
  int client_ = -1;
};

Status TcpServer::Open(std::uint16_t port) {
  const std::string wanted = "tcp:127.0.0.1:" + std::to_string(port);
  listener_ = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (listener_ < 0) return SystemError(wanted, "cannot create a socket", errno);
  const int on = 1;
  ::setsockopt(listener_, SOL_SOCKET, SO_REUSEADDR, &on, sizeof on);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = htons(port);
  if (::bind(listener_, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    return SystemError(wanted, "cannot listen", errno);
  }
  if (::listen(listener_, kListenBacklog) != 0) return SystemError(wanted, "cannot listen", errno);
  socklen_t length = sizeof address;
  if (::getsockname(listener_, reinterpret_cast<sockaddr*>(&address), &length) != 0) {
    return SystemError(wanted, "cannot read the listening port", errno);
  }
  return Start("tcp:127.0.0.1:" + std::to_string(ntohs(address.sin_port)));
}

void TcpServer::Serve(std::stop_token stop) {
  std::vector<std::uint8_t> pending;
  while (!stop.stop_requested()) {
    pollfd endpoint{listener_, POLLIN, 0};
    if (client_ >= 0) {
      endpoint = pollfd{client_, static_cast<short>(POLLIN | (pending.empty() ? 0 : POLLOUT)), 0};
    }
    Wait(std::span(&endpoint, 1));
    if (client_ < 0 && (endpoint.revents & POLLIN) != 0) {
      client_ = ::accept4(listener_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (client_ >= 0) {
        const int on = 1;
        ::setsockopt(client_, IPPROTO_TCP, TCP_NODELAY, &on, sizeof on);
        NewConnection();
        std::lock_guard input(input_mutex());
        SetInputFd(client_);
      }
      pending.clear();
    } else if (client_ >= 0 && (endpoint.revents & (POLLIN | POLLHUP | POLLERR)) != 0) {
      std::uint8_t chunk[4096];
      std::unique_lock input(input_mutex());
      const ssize_t n = ::recv(client_, chunk, sizeof chunk, MSG_DONTWAIT);
      if (n > 0) DeviceReceive(std::span(chunk, static_cast<std::size_t>(n)));
      input.unlock();
      if (n <= 0 && (n == 0 || (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR))) {
        DropClient(pending);  // the host closed its end
      }
    }
    DevicePoll(pending);
    if (client_ < 0) {
      pending.clear();
    } else if (!pending.empty() && !Flush(client_, pending, /*is_socket=*/true)) {
      DropClient(pending);
    }
    if (client_ >= 0 && DeviceWantsDisconnect()) DropClient(pending);
  }
  if (client_ >= 0) DropClient(pending);
  CloseFd(listener_);
}

}  // namespace
}  // namespace detail

Result<std::unique_ptr<DeviceServer>> ServeOnTcp(std::shared_ptr<SimulatedDevice> device,
                                                 std::shared_ptr<Clock> clock, std::uint16_t port) {
  if (device == nullptr || clock == nullptr) {
    return MakeError(ErrorCode::kInvalidArgument, "ServeOnTcp needs a device and a clock");
  }
  auto server = std::make_unique<detail::TcpServer>(std::move(device), std::move(clock));
  if (auto opened = server->Open(port); !opened) return std::unexpected(opened.error());
  return server;
}

}  // namespace probecal::traverse
