#include "probecal/core/file_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "probecal/core/temporary_files.hpp"

namespace probecal {
namespace {

Error IoError(const std::filesystem::path& path, std::string message,
              ErrorCode code = ErrorCode::kIo) {
  return Error{code, std::move(message), path.string(), 0, -1};
}

std::string Errno(const char* what) { return std::string(what) + ": " + std::strerror(errno); }

// Closes a descriptor on every path out of a function.
struct Descriptor {
  int fd = -1;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

Status CheckInputKind(const std::filesystem::path& path, const struct stat& st) {
  if (S_ISDIR(st.st_mode)) return std::unexpected(IoError(path, "is a directory, not a file"));
  if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode) || S_ISSOCK(st.st_mode)) {
    return std::unexpected(
        IoError(path, "is a device or socket, not a file", ErrorCode::kInvalidArgument));
  }
  return {};
}

// Opens `path` for reading and refuses what is not an input (CheckInputKind); `st` its fstat.
Status OpenInput(const std::filesystem::path& path, Descriptor& in, struct stat& st) {
  in.fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (in.fd < 0) return std::unexpected(IoError(path, Errno("cannot open")));
  if (::fstat(in.fd, &st) != 0) return std::unexpected(IoError(path, Errno("cannot stat")));
  return CheckInputKind(path, st);
}

Result<std::string> ReadFileBytes(const std::filesystem::path& path, std::size_t max_bytes) {
  Descriptor in;
  struct stat st {};
  if (auto ok = OpenInput(path, in, st); !ok) return std::unexpected(ok.error());
  if (S_ISREG(st.st_mode) && static_cast<std::size_t>(st.st_size) > max_bytes) {
    return std::unexpected(IoError(path,
                                   std::to_string(st.st_size >> 20) + " MiB: larger than the " +
                                       std::to_string(max_bytes >> 20) +
                                       " MiB a document of this kind may be",
                                   ErrorCode::kInvalidArgument));
  }
  // Straight into the string, sized from the file when it has a size (one byte more, so that a
  // whole read already sees the end), then on in chunks for whatever follows (pipes, /proc
  // files, growing files) up to kMaxStreamInputBytes beyond the size.
  const bool sized = S_ISREG(st.st_mode) && st.st_size > 0;
  const std::size_t limit =
      std::min(max_bytes, (sized ? static_cast<std::size_t>(st.st_size) : std::size_t{0}) +
                              kMaxStreamInputBytes) +
      1;  // the byte that shows the end
  std::string bytes;
  std::size_t used = 0;
  std::size_t want = sized ? static_cast<std::size_t>(st.st_size) + 1 : std::size_t{0};
  constexpr std::size_t kChunk = std::size_t{1} << 20;
  for (;;) {
    if (want == 0) want = kChunk;
    if (used + want > limit) {
      return std::unexpected(IoError(
          path,
          "more than " + std::to_string(limit >> 20) + " MiB: not an input this program reads",
          ErrorCode::kInvalidArgument));
    }
    bytes.resize(used + want);
    std::size_t got = 0;
    while (got < want) {
      const ssize_t r = ::read(in.fd, bytes.data() + used + got, want - got);
      if (r < 0 && errno == EINTR) continue;
      if (r < 0) return std::unexpected(IoError(path, Errno("read error")));
      if (r == 0) break;
      got += static_cast<std::size_t>(r);
    }
    used += got;
    if (got < want) break;
    want = 0;
  }
  bytes.resize(used);
  return bytes;
}

Result<std::string> ReadFilePrefix(const std::filesystem::path& path, std::size_t max_bytes) {
  Descriptor in;
  struct stat st {};
  if (auto ok = OpenInput(path, in, st); !ok) return std::unexpected(ok.error());
  std::string bytes(max_bytes, '\0');
  std::size_t got = 0;
  while (got < max_bytes) {
    const ssize_t r = ::read(in.fd, bytes.data() + got, max_bytes - got);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) return std::unexpected(IoError(path, Errno("read error")));
    if (r == 0) break;
    got += static_cast<std::size_t>(r);
  }
  bytes.resize(got);
  return bytes;
}

Result<std::filesystem::path> ResolveOutputTarget(const std::filesystem::path& output) {
  std::error_code ec;
  const auto link = std::filesystem::symlink_status(output, ec);
  std::filesystem::path target = output;
  if (!ec && std::filesystem::is_symlink(link)) {
    // Write where the link points (a dangling link: the file it names), so the link survives.
    target = std::filesystem::weakly_canonical(output, ec);
    if (ec) return std::unexpected(IoError(output, "cannot resolve the link: " + ec.message()));
  }
  struct stat st {};
  if (::stat(target.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    return std::unexpected(IoError(output,
                                   S_ISDIR(st.st_mode)
                                       ? "is a folder; give a file name as the output"
                                       : "is not a regular file (a device, FIFO or socket); "
                                         "outputs are written only to regular files",
                                   ErrorCode::kInvalidArgument));
  }
  return target;
}

Status CheckOutputPath(const std::filesystem::path& output,
                       std::span<const std::filesystem::path> inputs) {
  auto target = ResolveOutputTarget(output);
  if (!target) return std::unexpected(target.error());
  struct stat out {};
  if (::stat(target->c_str(), &out) == 0) {
    for (const auto& input : inputs) {
      struct stat in {};
      if (!input.empty() && ::stat(input.c_str(), &in) == 0 && in.st_dev == out.st_dev &&
          in.st_ino == out.st_ino) {
        return std::unexpected(IoError(output,
                                       "the output would replace an input (" + input.string() +
                                           "); choose another output path",
                                       ErrorCode::kInvalidArgument));
      }
    }
  }
  const std::filesystem::path dir = target->has_parent_path() ? target->parent_path() : ".";
  struct stat d {};
  if (::stat(dir.c_str(), &d) != 0 || !S_ISDIR(d.st_mode)) {
    return std::unexpected(IoError(output, "the folder " + dir.string() + " does not exist",
                                   ErrorCode::kInvalidArgument));
  }
  return {};
}

Status WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes) {
  auto target = ResolveOutputTarget(path);
  if (!target) return std::unexpected(target.error());
  TemporaryOutput tmp;
  if (auto ok = tmp.Create(*target); !ok) return std::unexpected(ok.error().At(path.string()));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t w = ::write(tmp.fd(), bytes.data() + done, bytes.size() - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      return std::unexpected(IoError(path, Errno("write failed")));
    }
    done += static_cast<std::size_t>(w);
  }
  if (auto ok = tmp.Commit(); !ok) return std::unexpected(ok.error().At(path.string()));
  return {};
}

}  // namespace probecal
