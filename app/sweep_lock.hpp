// One process at a time runs a sweep (issue 17: two `sweep --resume` of one sweep at once; the
// second failed at its first commit). The lock is `<library>.sweep-<id>.lock` held with flock:
// the kernel drops it when its process dies, so a resume after a SIGKILL is never blocked; the
// file holds the holder's process id for the message, and is removed when the lock is released.
#pragma once

#include <cstdint>
#include <filesystem>

#include "probecal/core/error.hpp"

namespace probecal::app {

class SweepLock {
 public:
  // The lock, or kInvalidArgument "sweep N is being run (or resumed) by process P".
  static Result<SweepLock> Take(const std::filesystem::path& library, std::int64_t sweep_id);
  SweepLock(SweepLock&& other) noexcept;
  SweepLock& operator=(SweepLock&&) = delete;
  SweepLock(const SweepLock&) = delete;
  SweepLock& operator=(const SweepLock&) = delete;
  ~SweepLock();

 private:
  SweepLock(std::filesystem::path path, int fd) : path_(std::move(path)), fd_(fd) {}
  std::filesystem::path path_;
  int fd_ = -1;
};

}  // namespace probecal::app
