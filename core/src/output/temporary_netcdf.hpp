// A NetCDF file written beside its target and renamed over it only when everything succeeded
// (flushed to disk first): the wind and profile writers leave nothing half-written.
#pragma once

#include <fcntl.h>
#include <netcdf.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "probecal/core/error.hpp"

namespace probecal::output::detail {

// The temporary file beside the target; removed (and the NetCDF handle aborted) unless
// Commit() renamed it over the target.
class TemporaryNetcdf {
 public:
  explicit TemporaryNetcdf(const std::filesystem::path& target) : target_(target) {}
  ~TemporaryNetcdf() {
    if (ncid_ >= 0) nc_abort(ncid_);
    if (!path_.empty()) ::unlink(path_.c_str());
  }
  TemporaryNetcdf(const TemporaryNetcdf&) = delete;
  TemporaryNetcdf& operator=(const TemporaryNetcdf&) = delete;

  Status Create() {
    const std::filesystem::path dir = target_.has_parent_path() ? target_.parent_path() : ".";
    std::string tmpl = (dir / ("." + target_.filename().string() + ".XXXXXX")).string();
    const int fd = ::mkstemp(tmpl.data());
    if (fd < 0) return IoError(std::string("cannot create output: ") + std::strerror(errno));
    ::close(fd);
    path_ = tmpl;
    const int status = nc_create(path_.c_str(), NC_NETCDF4 | NC_CLASSIC_MODEL | NC_CLOBBER, &ncid_);
    if (status != NC_NOERR) {
      ncid_ = -1;
      return IoError(std::string("cannot create NetCDF file: ") + nc_strerror(status));
    }
    return {};
  }

  [[nodiscard]] int ncid() const { return ncid_; }

  // Closes the NetCDF file, flushes it to disk and renames it over the target.
  Status Commit() {
    const int status = nc_close(ncid_);
    ncid_ = -1;
    if (status != NC_NOERR) return IoError(std::string("close failed: ") + nc_strerror(status));
    const int fd = ::open(path_.c_str(), O_RDONLY);
    if (fd < 0 || ::fsync(fd) != 0) {
      const int err = errno;
      if (fd >= 0) ::close(fd);
      return IoError(std::string("fsync failed: ") + std::strerror(err));
    }
    ::close(fd);
    // mkstemp creates 0600; give the file the usual permissions (umask applies).
    const mode_t mask = ::umask(0);
    ::umask(mask);
    ::chmod(path_.c_str(), 0666 & ~mask);
    if (std::rename(path_.c_str(), target_.c_str()) != 0) {
      return IoError(std::string("rename failed: ") + std::strerror(errno));
    }
    path_.clear();
    return {};
  }

 private:
  [[nodiscard]] std::unexpected<Error> IoError(std::string message) const {
    return std::unexpected(Error{ErrorCode::kIo, std::move(message), target_.string(), 0, -1});
  }

  std::filesystem::path target_;
  std::string path_;
  int ncid_ = -1;
};

}  // namespace probecal::output::detail
