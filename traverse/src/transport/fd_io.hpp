// Shared pieces of the POSIX transports (tty:, tcp:) and the device servers: errors that name
// the port, poll() with a real-time deadline that survives EINTR, and FdTransport, the
// poll-based Read/Write over one non-blocking file descriptor.
#pragma once

#include <poll.h>

#include <sys/types.h>
#include <chrono>
#include <cstdint>
#include <span>
#include <string>

#include "probecal/traverse/transport.hpp"

namespace probecal::traverse::detail {

// Error{code, message, file = port}.
std::unexpected<Error> PortError(const std::string& port, std::string message,
                                 ErrorCode code = ErrorCode::kIo);
// "<what>: <strerror(err)>".
std::unexpected<Error> SystemError(const std::string& port, const std::string& what, int err);
// "disconnected (<detail>)": the peer closed, the device vanished or the pty master went away.
std::unexpected<Error> DisconnectedError(const std::string& port, const std::string& detail);

// The errno of a failed open() of a device, worded for the user ("device does not exist").
std::unexpected<Error> OpenErrnoError(const std::string& port, int err);
// flock(LOCK_EX | LOCK_NB) refused: "port busy: ...".
std::unexpected<Error> BusyError(const std::string& port);

// True for errno values that mean the other end is gone.
bool IsDisconnectErrno(int err);

// poll() on one descriptor until `events` or an error condition, at most `timeout` of real
// time (negative = 0). Returns revents (0 on timeout) or -1 with errno set.
int PollOne(int fd, short events, Milliseconds timeout);

// Milliseconds left until `deadline`, rounded up, never negative.
Milliseconds Remaining(std::chrono::steady_clock::time_point deadline);

void CloseFd(int& fd);

// Read/Write/Close over a non-blocking descriptor; subclasses say how bytes are written (send
// with MSG_NOSIGNAL for sockets) and how pending input is dropped.
class FdTransport : public Transport {
 public:
  FdTransport(std::string port, int fd) : port_(std::move(port)), fd_(fd) {}
  ~FdTransport() override { FdTransport::Close(); }
  FdTransport(const FdTransport&) = delete;
  FdTransport& operator=(const FdTransport&) = delete;

  Status Write(std::span<const std::uint8_t> bytes, Milliseconds timeout) override;
  Result<std::size_t> Read(std::span<std::uint8_t> buffer, Milliseconds timeout) override;
  void Close() override { CloseFd(fd_); }
  [[nodiscard]] const std::string& port() const override { return port_; }

 protected:
  virtual ssize_t WriteSome(const std::uint8_t* data, std::size_t size) = 0;
  [[nodiscard]] int fd() const { return fd_; }

 private:
  std::string port_;
  int fd_;
};

}  // namespace probecal::traverse::detail
