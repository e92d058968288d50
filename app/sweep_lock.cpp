#include "sweep_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace probecal::app {

Result<SweepLock> SweepLock::Take(const std::filesystem::path& library, std::int64_t sweep_id) {
  const std::filesystem::path path =
      library.string() + ".sweep-" + std::to_string(sweep_id) + ".lock";
  for (int attempt = 0; attempt < 10; ++attempt) {
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) {
      return std::unexpected(Error{
          ErrorCode::kIo, std::string("cannot create the sweep lock: ") + std::strerror(errno),
          path.string(), 0, -1});
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      char pid[32] = {};
      const ssize_t n = ::pread(fd, pid, sizeof pid - 1, 0);
      ::close(fd);
      std::string holder = n > 0 ? std::string(pid, static_cast<std::size_t>(n)) : "?";
      while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
      return std::unexpected(Error{
          ErrorCode::kInvalidArgument,
          "sweep " + std::to_string(sweep_id) + " is being run (or resumed) by process " + holder,
          library.string(), 0, -1});
    }
    // The holder before us may have removed the file between our open and our lock: then the
    // lock is on a file nobody else will open; start again on the path as it is now.
    struct stat held {
    }, now{};
    if (::fstat(fd, &held) == 0 && ::stat(path.c_str(), &now) == 0 && held.st_ino == now.st_ino &&
        held.st_dev == now.st_dev) {
      const std::string pid = std::to_string(::getpid()) + "\n";
      if (::ftruncate(fd, 0) == 0) {
        [[maybe_unused]] const ssize_t w = ::pwrite(fd, pid.data(), pid.size(), 0);
      }
      return SweepLock(path, fd);
    }
    ::close(fd);
  }
  return std::unexpected(
      Error{ErrorCode::kIo, "the sweep lock keeps changing", path.string(), 0, -1});
}

SweepLock::SweepLock(SweepLock&& other) noexcept : path_(std::move(other.path_)), fd_(other.fd_) {
  other.fd_ = -1;
}

SweepLock::~SweepLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());  // while still held: the next taker opens a fresh file
  ::close(fd_);
}

}  // namespace probecal::app
