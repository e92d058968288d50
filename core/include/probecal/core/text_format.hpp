// printf-style formatting into a std::string for messages and reports (the compiler checks the
// arguments against the format). Messages stay readable without iostream manipulators.
#pragma once

#include <string>

namespace probecal {

[[gnu::format(printf, 1, 2)]] std::string FormatText(const char* format, ...);

}  // namespace probecal
