#include "probecal/core/temporary_files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <string>

namespace probecal {
namespace {

// The temporaries a signal handler removes: fixed slots, so the handler needs no allocation or
// lock (only atomics and unlink, both async-signal-safe).
struct Slot {
  std::atomic<int> state{0};  // 0 free, 1 being filled, 2 listed
  std::array<char, 4096> path{};
};
std::array<Slot, 64> slots;

int List(const std::filesystem::path& path) {
  const std::string& s = path.native();
  if (s.size() >= Slot{}.path.size()) return -1;
  for (int i = 0; i < static_cast<int>(slots.size()); ++i) {
    int expected = 0;
    if (slots[i].state.compare_exchange_strong(expected, 1)) {
      std::memcpy(slots[i].path.data(), s.c_str(), s.size() + 1);
      slots[i].state.store(2);
      return i;
    }
  }
  return -1;  // more than 64 at once: still removed by the destructors, just not on a signal
}

void Unlist(int& slot) {
  if (slot >= 0) slots[slot].state.store(0);
  slot = -1;
}

extern "C" void RemoveAndRaise(int sig) {
  for (auto& s : slots) {
    if (s.state.load() == 2) ::unlink(s.path.data());
  }
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

Error IoError(const std::filesystem::path& path, const char* what) {
  return Error{ErrorCode::kIo, std::string(what) + ": " + std::strerror(errno), path.string(), 0,
               -1};
}

std::filesystem::path FolderOf(const std::filesystem::path& target) {
  return target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
}

std::string Template(const std::filesystem::path& target) {
  return (FolderOf(target) / ("." + target.filename().string() + ".XXXXXX")).string();
}

Status SyncAndChmod(int fd, const std::filesystem::path& path) {
  if (::fsync(fd) != 0) return std::unexpected(IoError(path, "fsync failed"));
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  return {};
}

}  // namespace

TemporaryOutput::~TemporaryOutput() {
  if (fd_ >= 0) ::close(fd_);
  if (!named_.empty()) ::unlink(named_.c_str());
  Unlist(slot_);
}

Status TemporaryOutput::Create(const std::filesystem::path& target) {
  target_ = target;
  fd_ = ::open(FolderOf(target).c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0600);
  if (fd_ >= 0) return {};
  // No O_TMPFILE on this file system (or an old kernel): a named temporary, listed for signals.
  std::string tmpl = Template(target);
  fd_ = ::mkstemp(tmpl.data());
  if (fd_ < 0) return std::unexpected(IoError(target, "cannot create output"));
  named_ = tmpl;
  slot_ = List(named_);
  return {};
}

Status TemporaryOutput::Commit() {
  if (auto ok = SyncAndChmod(fd_, target_); !ok) return ok;
  if (named_.empty()) {
    // Name the unnamed file (listed while it has a name), then rename it over the target:
    // linkat cannot replace an existing file.
    const std::string proc = "/proc/self/fd/" + std::to_string(fd_);
    for (int attempt = 0; named_.empty(); ++attempt) {
      std::string name = Template(target_);
      name.resize(name.size() - 6);
      name += std::to_string(::getpid() % 100000) + "_" + std::to_string(attempt);
      slot_ = List(name);
      if (::linkat(AT_FDCWD, proc.c_str(), AT_FDCWD, name.c_str(), AT_SYMLINK_FOLLOW) == 0 ||
          ::linkat(fd_, "", AT_FDCWD, name.c_str(), AT_EMPTY_PATH) == 0) {
        named_ = name;
      } else {
        Unlist(slot_);
        if (errno != EEXIST || attempt > 100)
          return std::unexpected(IoError(target_, "link failed"));
      }
    }
  }
  if (::close(fd_) != 0) {
    fd_ = -1;
    return std::unexpected(IoError(target_, "close failed"));
  }
  fd_ = -1;
  if (std::rename(named_.c_str(), target_.c_str()) != 0) {
    return std::unexpected(IoError(target_, "rename failed"));
  }
  named_.clear();
  Unlist(slot_);
  return {};
}

TemporaryPath::~TemporaryPath() {
  if (!path_.empty()) ::unlink(path_.c_str());
  Unlist(slot_);
}

Result<std::filesystem::path> TemporaryPath::Create(const std::filesystem::path& target) {
  target_ = target;
  std::string tmpl = Template(target);
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0) return std::unexpected(IoError(target, "cannot create output"));
  ::close(fd);
  path_ = tmpl;
  slot_ = List(path_);
  return path_;
}

Status TemporaryPath::Commit() {
  const int fd = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::unexpected(IoError(target_, "cannot reopen output"));
  Status synced = SyncAndChmod(fd, target_);
  ::close(fd);
  if (!synced) return synced;
  if (std::rename(path_.c_str(), target_.c_str()) != 0) {
    return std::unexpected(IoError(target_, "rename failed"));
  }
  path_.clear();
  Unlist(slot_);
  return {};
}

void RemoveTemporariesOnSignals() {
  for (int sig : {SIGTERM, SIGINT, SIGHUP}) {
    struct sigaction sa {};
    sa.sa_handler = RemoveAndRaise;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND;
    ::sigaction(sig, &sa, nullptr);
  }
}

}  // namespace probecal
