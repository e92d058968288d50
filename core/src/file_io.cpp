#include "probecal/core/file_io.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace probecal {

Result<std::string> ReadFileBytes(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return std::unexpected(
        Error{ErrorCode::kIo, "is a directory, not a file", path.string(), 0, -1});
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return std::unexpected(Error{
        ErrorCode::kIo, std::string("cannot open: ") + std::strerror(errno), path.string(), 0, -1});
  }
  // Straight into the string, sized from the file when it has a size (one byte more, so that a
  // whole read already sees the end; a stringstream copied a 70 MB DAQ file twice), then on in
  // chunks for whatever follows (pipes, /proc files, growing files).
  std::string bytes;
  const auto size = std::filesystem::is_regular_file(path, ec)
                        ? std::filesystem::file_size(path, ec)
                        : std::uintmax_t{0};
  std::size_t used = 0;
  std::size_t want = ec || size == 0 ? std::size_t{0} : static_cast<std::size_t>(size) + 1;
  constexpr std::size_t kChunk = std::size_t{1} << 20;
  for (;;) {
    if (want == 0) want = kChunk;
    bytes.resize(used + want);
    in.read(bytes.data() + used, static_cast<std::streamsize>(want));
    const auto got = static_cast<std::size_t>(in.gcount());
    used += got;
    if (got < want || in.eof()) break;
    want = 0;
  }
  if (in.bad()) return std::unexpected(Error{ErrorCode::kIo, "read error", path.string(), 0, -1});
  bytes.resize(used);
  return bytes;
}

Status WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  std::string tmpl = (dir / ("." + path.filename().string() + ".XXXXXX")).string();
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0) {
    return std::unexpected(Error{ErrorCode::kIo,
                                 std::string("cannot create output: ") + std::strerror(errno),
                                 path.string(), 0, -1});
  }
  auto fail = [&](const char* what) -> Status {
    const int err = errno;
    ::close(fd);
    ::unlink(tmpl.c_str());
    return std::unexpected(
        Error{ErrorCode::kIo, std::string(what) + ": " + std::strerror(err), path.string(), 0, -1});
  };
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t w = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      return fail("write failed");
    }
    done += static_cast<std::size_t>(w);
  }
  if (::fsync(fd) != 0) return fail("fsync failed");
  // mkstemp creates 0600; give the file the usual permissions (umask applies).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  if (::close(fd) != 0) {
    ::unlink(tmpl.c_str());
    return std::unexpected(Error{ErrorCode::kIo, "close failed", path.string(), 0, -1});
  }
  if (std::rename(tmpl.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmpl.c_str());
    return std::unexpected(Error{
        ErrorCode::kIo, std::string("rename failed: ") + std::strerror(err), path.string(), 0, -1});
  }
  return {};
}

}  // namespace probecal
