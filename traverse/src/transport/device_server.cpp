#include "device_server.hpp"

#include <sys/eventfd.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <system_error>
#include <thread>

#include "fd_io.hpp"

namespace probecal::traverse::detail {

DeviceServerBase::DeviceServerBase(std::shared_ptr<SimulatedDevice> device,
                                   std::shared_ptr<Clock> clock)
    : device_(std::move(device)),
      clock_(std::move(clock)),
      wake_fd_(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) {}

DeviceServerBase::~DeviceServerBase() {
  Stop();
  CloseFd(wake_fd_);
}

Status DeviceServerBase::Start(std::string port) {
  port_ = std::move(port);
  if (wake_fd_ < 0) return SystemError(port_, "cannot create the server's wake-up event", errno);
  virtual_clock_ = dynamic_cast<VirtualClock*>(clock_.get());
  if (virtual_clock_ != nullptr) {
    virtual_clock_->TrackPort(port_);
    quiescer_id_ = virtual_clock_->AddQuiescer([this] { Quiesce(); });
  }
  try {
    thread_ = std::jthread([this](std::stop_token stop) { Serve(std::move(stop)); });
  } catch (const std::system_error& e) {
    return PortError(port_, std::string("cannot start the server thread: ") + e.what());
  }
  return {};
}

void DeviceServerBase::Stop() {
  std::lock_guard lock(stop_mutex_);
  if (quiescer_id_ >= 0) {
    virtual_clock_->RemoveQuiescer(quiescer_id_);
    virtual_clock_->UntrackPort(port_);
    quiescer_id_ = -1;
  }
  if (!thread_.joinable()) return;
  thread_.request_stop();
  Wake();
  thread_.join();
}

void DeviceServerBase::Quiesce() {
  // Bounded: a device that does not read (a simulated hang) must not stop the clock for long.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(50);
  while (std::chrono::steady_clock::now() < deadline) {
    int unread = 0;
    {
      std::lock_guard lock(input_mutex_);
      const int fd = input_fd_.load();
      if (fd < 0 || ::ioctl(fd, FIONREAD, &unread) != 0 || unread <= 0) return;
    }
    Wake();
    std::this_thread::yield();
  }
}

void DeviceServerBase::WithDevice(const std::function<void(SimulatedDevice&)>& f) {
  {
    std::lock_guard lock(device_mutex_);
    f(*device_);
  }
  Wake();  // the device may have something to send now
}

void DeviceServerBase::Wake() {
  if (wake_fd_ < 0) return;
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t n = ::write(wake_fd_, &one, sizeof one);
}

void DeviceServerBase::Wait(std::span<pollfd> fds) {
  std::array<pollfd, 3> all{};
  all[0] = pollfd{wake_fd_, POLLIN, 0};
  const std::size_t count = std::min<std::size_t>(fds.size(), all.size() - 1);
  std::copy_n(fds.begin(), count, all.begin() + 1);
  Nanoseconds budget = kServerTick;
  if (!clock_->IsVirtual() && next_event_.has_value()) {
    budget = std::clamp(*next_event_ - clock_->Now(), Nanoseconds{0}, kServerTick);
  }
  const timespec wait{0, static_cast<long>(budget.count())};
  const int ready = ::ppoll(all.data(), count + 1, &wait, nullptr);
  if (ready > 0 && (all[0].revents & POLLIN) != 0) {
    std::uint64_t value = 0;
    [[maybe_unused]] const ssize_t n = ::read(wake_fd_, &value, sizeof value);
  }
  for (std::size_t i = 0; i < count; ++i) fds[i].revents = ready > 0 ? all[i + 1].revents : 0;
}

void DeviceServerBase::DeviceReceive(std::span<const std::uint8_t> bytes) {
  {
    std::lock_guard lock(device_mutex_);
    device_->Receive(bytes, clock_->Now());
  }
  if (virtual_clock_ != nullptr) virtual_clock_->NoteReceived(port_, bytes.size());
}

void DeviceServerBase::NewConnection() {
  if (virtual_clock_ != nullptr) virtual_clock_->ForgetInFlight(port_);
}

void DeviceServerBase::DevicePoll(std::vector<std::uint8_t>& pending) {
  std::lock_guard lock(device_mutex_);
  device_->Poll(clock_->Now(), pending);
  if (pending.size() > kMaxPendingOutput) pending.resize(kMaxPendingOutput);
  next_event_ = device_->NextEventTime();
}

bool DeviceServerBase::DeviceWantsDisconnect() {
  std::lock_guard lock(device_mutex_);
  return device_->WantsDisconnect();
}

void DeviceServerBase::DeviceDisconnected() {
  {
    std::lock_guard lock(device_mutex_);
    device_->Disconnected(clock_->Now());
  }
  NewConnection();  // what the host sent on the old connection is lost
}

bool DeviceServerBase::Flush(int fd, std::vector<std::uint8_t>& pending, bool is_socket) {
  std::size_t sent = 0;
  while (sent < pending.size()) {
    const std::size_t size = pending.size() - sent;
    const ssize_t n = is_socket
                          ? ::send(fd, pending.data() + sent, size, MSG_NOSIGNAL | MSG_DONTWAIT)
                          : ::write(fd, pending.data() + sent, size);
    if (n > 0) {
      sent += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) {
      pending.erase(pending.begin(), pending.begin() + static_cast<std::ptrdiff_t>(sent));
      return false;
    }
    break;  // the endpoint is full: keep the rest for the next turn
  }
  pending.erase(pending.begin(), pending.begin() + static_cast<std::ptrdiff_t>(sent));
  return true;
}

}  // namespace probecal::traverse::detail
