// Small helpers around the libnetcdf C API for the wind files: the one lock that serialises all
// libnetcdf calls (the library is not thread-safe), status-to-Error conversion and text
// attributes.
#pragma once

#include <netcdf.h>

#include <mutex>
#include <string>
#include <string_view>

#include "probecal/core/error.hpp"

namespace probecal::output::detail {

inline std::mutex& NetcdfMutex() {
  static std::mutex mutex;
  return mutex;
}

// "what: <nc_strerror>", naming the variable when there is one; the caller adds the file.
inline std::unexpected<Error> NetcdfError(ErrorCode code, int status, std::string_view what,
                                          std::string_view variable = {}) {
  std::string message;
  if (!variable.empty()) message = "variable '" + std::string(variable) + "': ";
  message += std::string(what) + ": " + nc_strerror(status);
  return MakeError(code, std::move(message));
}

inline int PutText(int ncid, int varid, const char* name, std::string_view value) {
  return nc_put_att_text(ncid, varid, name, value.size(), value.data());
}

}  // namespace probecal::output::detail
