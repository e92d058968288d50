// ServeOnPty: the device behind a pseudo-terminal. The server holds only the master; the driver
// opens the slave ("tty:/dev/pts/N") like a serial port. While no process has the slave open the
// master reports POLLHUP: the server then waits a tick at a time, drops the device's output (no
// one is on the line) and, when a client goes away, tells the device (Disconnected). A client
// may close and reopen the slave any number of times.
//
// An injected disconnect (WantsDisconnect) closes the master: the driver's reads and writes fail
// with "disconnected" and the slave's name disappears. The server then stays closed (a new
// pseudo-terminal would have a new name the driver could not know); its thread keeps the
// device's clock-driven state running until Stop().
#include <fcntl.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <climits>

#include "device_server.hpp"
#include "fd_io.hpp"

namespace probecal::traverse {
namespace detail {
namespace {

class PtyServer final : public DeviceServerBase {
 public:
  using DeviceServerBase::DeviceServerBase;
  ~PtyServer() override {
    Stop();
    CloseFd(master_);
  }
  PtyServer(const PtyServer&) = delete;
  PtyServer& operator=(const PtyServer&) = delete;

  Status Open();

 private:
  void Serve(std::stop_token stop) override;

  int master_ = -1;
};

Status PtyServer::Open() {
  termios raw{};
  ::cfmakeraw(&raw);
  int slave = -1;
  if (::openpty(&master_, &slave, nullptr, &raw, nullptr) != 0) {
    return SystemError("tty:", "cannot create a pseudo-terminal", errno);
  }
  char name[PATH_MAX] = {};
  const int named = ::ttyname_r(slave, name, sizeof name);
  ::close(slave);  // only the driver holds the slave; see the comment at the top
  if (named != 0) return SystemError("tty:", "cannot name the pseudo-terminal", named);
  const int flags = ::fcntl(master_, F_GETFL);
  if (flags < 0 || ::fcntl(master_, F_SETFL, flags | O_NONBLOCK) != 0 ||
      ::fcntl(master_, F_SETFD, FD_CLOEXEC) != 0) {
    return SystemError(std::string("tty:") + name, "cannot configure the pty master", errno);
  }
  return Start(std::string("tty:") + name);
}

void PtyServer::Serve(std::stop_token stop) {
  std::vector<std::uint8_t> pending;
  bool connected = false;
  auto forget_input = [this] {
    std::lock_guard input(input_mutex());
    SetInputFd(-1);
  };
  {
    std::lock_guard input(input_mutex());
    SetInputFd(master_);
  }
  while (!stop.stop_requested()) {
    // A master without a client reports POLLHUP at once: then only the tick (or a wake-up) ends
    // the wait.
    const short events = static_cast<short>(POLLIN | (pending.empty() ? 0 : POLLOUT));
    pollfd endpoint{connected ? master_ : -1, events, 0};
    Wait(std::span(&endpoint, 1));
    if (master_ >= 0) {
      std::unique_lock input(input_mutex());
      const int revents = PollOne(master_, POLLIN, Milliseconds{0});
      if (revents > 0 && (revents & POLLIN) != 0) {
        std::uint8_t chunk[4096];
        const ssize_t n = ::read(master_, chunk, sizeof chunk);
        if (n > 0) DeviceReceive(std::span(chunk, static_cast<std::size_t>(n)));
      }
      input.unlock();
      const bool client = revents >= 0 && (revents & (POLLHUP | POLLERR)) == 0;
      if (connected && !client) {
        pending.clear();
        DeviceDisconnected();
      }
      connected = client;
    }
    DevicePoll(pending);
    if (!connected) {
      pending.clear();
    } else if (!pending.empty()) {
      Flush(master_, pending, /*is_socket=*/false);  // EIO here shows up as POLLHUP next turn
    }
    if (master_ >= 0 && DeviceWantsDisconnect()) {
      DeviceDisconnected();  // before the driver can see it
      forget_input();
      CloseFd(master_);
      connected = false;
      pending.clear();
    }
  }
  forget_input();
  if (master_ >= 0) {
    DeviceDisconnected();
    CloseFd(master_);
  }
}

}  // namespace
}  // namespace detail

Result<std::unique_ptr<DeviceServer>> ServeOnPty(std::shared_ptr<SimulatedDevice> device,
                                                 std::shared_ptr<Clock> clock) {
  if (device == nullptr || clock == nullptr) {
    return MakeError(ErrorCode::kInvalidArgument, "ServeOnPty needs a device and a clock");
  }
  auto server = std::make_unique<detail::PtyServer>(std::move(device), std::move(clock));
  if (auto opened = server->Open(); !opened) return std::unexpected(opened.error());
  return server;
}

}  // namespace probecal::traverse
