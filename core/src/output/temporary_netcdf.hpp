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
#include "probecal/core/file_io.hpp"
#include "probecal/core/temporary_files.hpp"

namespace probecal::output::detail {

// The temporary file beside the target; removed (and the NetCDF handle aborted) unless
// Commit() renamed it over the target.
class TemporaryNetcdf {
 public:
  explicit TemporaryNetcdf(const std::filesystem::path& target) : target_(target) {}
  ~TemporaryNetcdf() {
    if (ncid_ >= 0) nc_abort(ncid_);
  }
  TemporaryNetcdf(const TemporaryNetcdf&) = delete;
  TemporaryNetcdf& operator=(const TemporaryNetcdf&) = delete;

  Status Create() {
    auto resolved = ResolveOutputTarget(target_);
    if (!resolved) return std::unexpected(resolved.error());
    auto path = temporary_.Create(*resolved);
    if (!path) return std::unexpected(path.error().At(target_.string()));
    path_ = path->string();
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
    if (auto ok = temporary_.Commit(); !ok) return std::unexpected(ok.error().At(target_.string()));
    return {};
  }

 private:
  [[nodiscard]] std::unexpected<Error> IoError(std::string message) const {
    return std::unexpected(Error{ErrorCode::kIo, std::move(message), target_.string(), 0, -1});
  }

  std::filesystem::path target_;
  TemporaryPath temporary_;
  std::string path_;
  int ncid_ = -1;
};

}  // namespace probecal::output::detail
