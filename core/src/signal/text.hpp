// Error-message text for the signal and wind areas (g++ 12 has no std::format): the arguments
// streamed one after another, numbers with 8 significant digits.
#pragma once

#include <sstream>
#include <string>

namespace probecal::signal::detail {

template <class... Args>
std::string Str(const Args&... args) {
  std::ostringstream out;
  out.precision(8);
  (out << ... << args);
  return out.str();
}

}  // namespace probecal::signal::detail
