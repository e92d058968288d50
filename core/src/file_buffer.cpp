#include "probecal/core/file_buffer.hpp"

#include "probecal/core/file_io.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <utility>

namespace probecal {
namespace {

Error IoError(const std::filesystem::path& path, const std::string& what) {
  return Error{ErrorCode::kIo, what, path.string(), 0, -1};
}

}  // namespace

FileBuffer::FileBuffer(FileBuffer&& other) noexcept
    : data_(std::exchange(other.data_, nullptr)),
      size_(std::exchange(other.size_, 0)),
      capacity_(std::exchange(other.capacity_, 0)) {}

FileBuffer& FileBuffer::operator=(FileBuffer&& other) noexcept {
  if (this != &other) {
    FileBuffer gone(std::move(*this));
    data_ = std::exchange(other.data_, nullptr);
    size_ = std::exchange(other.size_, 0);
    capacity_ = std::exchange(other.capacity_, 0);
  }
  return *this;
}

FileBuffer::~FileBuffer() {
  if (data_ != nullptr) ::munmap(data_, capacity_);
}

// Grows the buffer to at least `capacity` bytes, keeping its contents.
bool FileBuffer::Reserve(std::size_t capacity) {
  if (capacity <= capacity_) return true;
  void* p = ::mmap(nullptr, capacity, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) return false;
  // Advice only: where the kernel has no huge pages (or THP is off) this is ordinary memory.
  ::madvise(p, capacity, MADV_HUGEPAGE);
  if (data_ != nullptr) {
    std::memcpy(p, data_, size_);
    ::munmap(data_, capacity_);
  }
  data_ = static_cast<char*>(p);
  capacity_ = capacity;
  return true;
}

Result<FileBuffer> FileBuffer::Read(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0)
    return std::unexpected(IoError(path, std::string("cannot open: ") + std::strerror(errno)));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    return std::unexpected(IoError(path, std::string("cannot stat: ") + std::strerror(errno)));
  }
  if (auto ok = CheckInputKind(path, st); !ok) return std::unexpected(ok.error());
  const std::size_t limit =
      (S_ISREG(st.st_mode) ? static_cast<std::size_t>(st.st_size) : 0) + kMaxStreamInputBytes;
  constexpr std::size_t kChunk = std::size_t{1} << 20;
  FileBuffer out;
  // One byte more than the reported size, so that a file read to its end needs no second buffer
  // to see end-of-file.
  const std::size_t first =
      S_ISREG(st.st_mode) && st.st_size > 0 ? static_cast<std::size_t>(st.st_size) + 1 : kChunk;
  if (!out.Reserve(first)) return std::unexpected(IoError(path, "out of memory for the file"));
  for (;;) {
    if (out.size_ == out.capacity_ && out.capacity_ >= limit) {
      return std::unexpected(Error{
          ErrorCode::kInvalidArgument,
          "more than " + std::to_string(limit >> 20) + " MiB: not an input this program reads",
          path.string(), 0, -1});
    }
    if (out.size_ == out.capacity_ && !out.Reserve(2 * out.capacity_)) {
      return std::unexpected(IoError(path, "out of memory for the file"));
    }
    const ssize_t got = ::read(fd, out.data_ + out.size_, out.capacity_ - out.size_);
    if (got < 0) {
      if (errno == EINTR) continue;
      return std::unexpected(IoError(path, std::string("read error: ") + std::strerror(errno)));
    }
    if (got == 0) break;
    out.size_ += static_cast<std::size_t>(got);
  }
  return out;
}

}  // namespace probecal
