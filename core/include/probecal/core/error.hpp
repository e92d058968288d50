// Errors as values. Every failure that a user can cause (bad file, bad option, singular fit)
// travels as an Error inside a Result; exceptions never cross a library boundary, a thread or a
// signal. An Error names where it happened (file and line, or byte offset) so the message the user
// sees can point at the exact place.
#pragma once

#include <cstdint>
#include <expected>
#include <string>
#include <utility>

namespace probecal {

enum class ErrorCode {
  kInvalidArgument,  // an option or parameter out of its documented range
  kParse,            // malformed input bytes
  kIo,               // the file system or a device refused
  kUnsupported,      // valid input we do not handle (e.g. a 7-hole probe)
  kNumerical,        // singular or ill-conditioned problem
  kCancelled,        // the progress callback asked to stop
};

struct Error {
  ErrorCode code = ErrorCode::kInvalidArgument;
  std::string message;
  std::string file;          // empty when the error is not tied to a file
  std::int64_t line = 0;     // 1-based; 0 when unknown
  std::int64_t offset = -1;  // byte offset; -1 when unknown

  // "file:line: message", "file: byte 123: message" or just "message".
  [[nodiscard]] std::string ToString() const;

  // Returns a copy that names `file_name` (and `line_number` when given and not already set).
  [[nodiscard]] Error At(std::string file_name, std::int64_t line_number = 0) const;
};

template <class T>
using Result = std::expected<T, Error>;

using Status = std::expected<void, Error>;

inline std::unexpected<Error> MakeError(ErrorCode code, std::string message) {
  return std::unexpected(Error{code, std::move(message), {}, 0, -1});
}

inline std::unexpected<Error> MakeParseError(std::string file, std::int64_t line,
                                             std::string message) {
  return std::unexpected(Error{ErrorCode::kParse, std::move(message), std::move(file), line, -1});
}

}  // namespace probecal
