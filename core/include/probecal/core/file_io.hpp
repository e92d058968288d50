// Whole-file reads and all-or-nothing writes. A failed or interrupted write never leaves a
// half-written output behind: bytes go to an unnamed temporary file (O_TMPFILE, so even SIGKILL
// leaves nothing) or a named one beside the target, are flushed, and replace the target only
// when everything succeeded. Outputs never replace what is not a regular file (a device node,
// FIFO, socket or folder) nor one of the command's inputs (issue 17).
#pragma once

#include <sys/stat.h>

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "probecal/core/error.hpp"

namespace probecal {

// The most read from a stream without a size (a pipe, /proc): a guard against input that never
// ends. Regular files are read whole whatever their size.
inline constexpr std::size_t kMaxStreamInputBytes = std::size_t{4} << 30;

// The largest probecal JSON document (calibration, flight configuration, sweep plan, rig
// configuration) read: a calibration of the local method with 20 000 points is ~6 MB.
inline constexpr std::size_t kMaxJsonDocumentBytes = std::size_t{64} << 20;

// The file's bytes; a regular file larger than `max_bytes` is refused before it is read.
Result<std::string> ReadFileBytes(const std::filesystem::path& path,
                                  std::size_t max_bytes = static_cast<std::size_t>(-1));

// At most the first `max_bytes` of a file (fewer when it is shorter): a look at its start before
// it is read whole.
Result<std::string> ReadFilePrefix(const std::filesystem::path& path, std::size_t max_bytes);

// Refuses to read a device node or socket (`/dev/zero` as a log would be read until memory ran
// out); `st` is the opened file's fstat.
Status CheckInputKind(const std::filesystem::path& path, const struct stat& st);

// Refuses an output path that would destroy something or cannot be written: an existing path
// that is not a regular file (followed through symbolic links), one that is the same file as
// one of `inputs` (by device and inode, so links and other spellings count), or one whose
// folder does not exist. Commands call it before they start work; the writers check again.
Status CheckOutputPath(const std::filesystem::path& output,
                       std::span<const std::filesystem::path> inputs = {});

// The file the bytes for `output` go to: `output` itself, or the file its symbolic link names
// (so that the link survives the write); an error when that exists and is not a regular file.
Result<std::filesystem::path> ResolveOutputTarget(const std::filesystem::path& output);

Status WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace probecal
