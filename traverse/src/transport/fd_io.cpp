#include "fd_io.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace probecal::traverse::detail {

using SteadyTime = std::chrono::steady_clock;

std::unexpected<Error> PortError(const std::string& port, std::string message, ErrorCode code) {
  return std::unexpected(Error{code, std::move(message), port, 0, -1});
}

std::unexpected<Error> SystemError(const std::string& port, const std::string& what, int err) {
  return PortError(port, what + ": " + std::strerror(err));
}

std::unexpected<Error> DisconnectedError(const std::string& port, const std::string& detail) {
  return PortError(port, "disconnected (" + detail + ")");
}

std::unexpected<Error> OpenErrnoError(const std::string& port, int err) {
  switch (err) {
    case ENOENT:
      return PortError(port, "cannot open: device does not exist");
    case EACCES:
      return PortError(port, "cannot open: permission denied (is the user in group dialout?)");
    case EBUSY:
      return PortError(port, "port busy: the device refuses a second open");
    default:
      return SystemError(port, "cannot open", err);
  }
}

std::unexpected<Error> BusyError(const std::string& port) {
  return PortError(port,
                   "port busy: another transport (in this or another program) holds its "
                   "exclusive lock");
}

bool IsDisconnectErrno(int err) {
  switch (err) {
    case EIO:
    case EPIPE:
    case ECONNRESET:
    case ECONNABORTED:
    case ENOTCONN:
    case ENXIO:
    case ENODEV:
    case ESHUTDOWN:
    case ETIMEDOUT:
      return true;
    default:
      return false;
  }
}

Milliseconds Remaining(SteadyTime::time_point deadline) {
  const auto left = std::chrono::ceil<Milliseconds>(deadline - SteadyTime::now());
  return std::max(left, Milliseconds{0});
}

int PollOne(int fd, short events, Milliseconds timeout) {
  const auto deadline = SteadyTime::now() + std::max(timeout, Milliseconds{0});
  for (;;) {
    pollfd entry{fd, events, 0};
    const auto wait = static_cast<int>(
        std::min<std::int64_t>(Remaining(deadline).count(), std::int64_t{1} << 30));
    const int ready = ::poll(&entry, 1, wait);
    if (ready > 0) return entry.revents;
    if (ready == 0) return 0;
    if (errno != EINTR) return -1;
  }
}

void CloseFd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

Status FdTransport::Write(std::span<const std::uint8_t> bytes, Milliseconds timeout) {
  if (fd_ < 0) return PortError(port_, "write on a closed transport");
  const auto deadline = SteadyTime::now() + std::max(timeout, Milliseconds{0});
  std::size_t sent = 0;
  while (sent < bytes.size()) {
    const ssize_t n = WriteSome(bytes.data() + sent, bytes.size() - sent);
    if (n > 0) {
      sent += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) {
      const int err = errno;
      if (IsDisconnectErrno(err)) return DisconnectedError(port_, std::strerror(err));
      return SystemError(port_, "write", err);
    }
    const int revents = PollOne(fd_, POLLOUT, Remaining(deadline));
    if (revents < 0) return SystemError(port_, "poll", errno);
    if (revents == 0) {
      return PortError(port_, "write timed out after " + std::to_string(timeout.count()) + " ms (" +
                                  std::to_string(sent) + " of " + std::to_string(bytes.size()) +
                                  " bytes accepted)");
    }
    if ((revents & POLLOUT) == 0) {
      if ((revents & POLLNVAL) != 0) return PortError(port_, "descriptor is not open");
      return DisconnectedError(port_, (revents & POLLHUP) != 0 ? "hang-up" : "error condition");
    }
  }
  return {};
}

Result<std::size_t> FdTransport::Read(std::span<std::uint8_t> buffer, Milliseconds timeout) {
  if (fd_ < 0) return PortError(port_, "read on a closed transport");
  const auto deadline = SteadyTime::now() + std::max(timeout, Milliseconds{0});
  for (;;) {
    const int revents = PollOne(fd_, POLLIN, Remaining(deadline));
    if (revents < 0) return SystemError(port_, "poll", errno);
    if (revents == 0) return std::size_t{0};
    if ((revents & POLLNVAL) != 0) return PortError(port_, "descriptor is not open");
    const bool hang_up = (revents & (POLLHUP | POLLERR)) != 0;
    if (buffer.empty()) {
      if (hang_up) return DisconnectedError(port_, "hang-up");
      return std::size_t{0};
    }
    // Data that arrived before a hang-up is still handed out; the next read reports the end.
    const ssize_t n = ::read(fd_, buffer.data(), buffer.size());
    if (n > 0) return static_cast<std::size_t>(n);
    if (n == 0) return DisconnectedError(port_, "end of stream");
    const int err = errno;
    if (err == EAGAIN || err == EWOULDBLOCK || err == EINTR) {
      if (hang_up) return DisconnectedError(port_, "hang-up");
      if (SteadyTime::now() >= deadline) return std::size_t{0};
      continue;
    }
    if (IsDisconnectErrno(err)) return DisconnectedError(port_, std::strerror(err));
    return SystemError(port_, "read", err);
  }
}

}  // namespace probecal::traverse::detail
