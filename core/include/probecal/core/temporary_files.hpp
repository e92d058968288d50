// Temporary files of the all-or-nothing writers, and their removal when a signal ends the
// process (issue 17: a SIGTERM during `apply`'s write left a 77 MB `.out.csv.XXXXXX`).
// TemporaryOutput writes through an unnamed O_TMPFILE descriptor in the target's folder: until
// Commit nothing on disk has a name, so even SIGKILL leaves nothing. TemporaryPath is for the
// writers that need a path (libnetcdf, matio): a named `.NAME.XXXXXX` beside the target, listed
// for removal by the handlers RemoveTemporariesOnSignals installs.
#pragma once

#include <filesystem>

#include "probecal/core/error.hpp"

namespace probecal {

class TemporaryOutput {
 public:
  TemporaryOutput() = default;
  TemporaryOutput(const TemporaryOutput&) = delete;
  TemporaryOutput& operator=(const TemporaryOutput&) = delete;
  ~TemporaryOutput();

  // An unnamed file in the folder of `target` (a named one where the file system has no
  // O_TMPFILE); `target` must already be resolved (ResolveOutputTarget).
  Status Create(const std::filesystem::path& target);
  [[nodiscard]] int fd() const { return fd_; }
  // Flushes to disk, gives the usual permissions (0666 less the umask) and replaces the target.
  Status Commit();

 private:
  std::filesystem::path target_, named_;
  int fd_ = -1;
  int slot_ = -1;
};

class TemporaryPath {
 public:
  TemporaryPath() = default;
  TemporaryPath(const TemporaryPath&) = delete;
  TemporaryPath& operator=(const TemporaryPath&) = delete;
  ~TemporaryPath();  // removes the file unless committed

  // Creates `.NAME.XXXXXX` beside `target` (resolved) and returns its path.
  Result<std::filesystem::path> Create(const std::filesystem::path& target);
  // Flushes the written file to disk, sets its permissions and renames it over the target.
  Status Commit();

 private:
  std::filesystem::path target_, path_;
  int slot_ = -1;
};

// Installs handlers for SIGTERM, SIGINT and SIGHUP that remove every temporary still listed and
// then end the process as the signal would have. The headless commands call it once.
void RemoveTemporariesOnSignals();

}  // namespace probecal
