#include "probecal/core/error.hpp"

#include <sstream>

namespace probecal {

std::string Error::ToString() const {
  std::ostringstream out;
  if (!file.empty()) {
    out << file;
    if (line > 0) {
      out << ':' << line;
    } else if (offset >= 0) {
      out << ": byte " << offset;
    }
    out << ": ";
  } else if (line > 0) {
    out << "line " << line << ": ";
  }
  out << message;
  return out.str();
}

Error Error::At(std::string file_name, std::int64_t line_number) const {
  Error copy = *this;
  if (copy.file.empty()) copy.file = std::move(file_name);
  if (copy.line == 0 && line_number > 0) copy.line = line_number;
  return copy;
}

}  // namespace probecal
