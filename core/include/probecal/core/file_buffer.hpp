// A whole input file in memory, for the large flight streams (a 20-minute 1 kHz probe DAQ table
// is 70 MB). ReadFileBytes fills a std::string, whose memory the kernel faults in one 4 kB page
// at a time (zeroed, then overwritten by the read): a quarter of a second for 70 MB on a virtual
// machine. A FileBuffer reads into anonymous memory that asks for transparent huge pages, which
// takes a tenth of that. It is read, not mapped from the file: a file truncated by another
// program while it is parsed cannot fault the process (SIGBUS).
#pragma once

#include <cstddef>
#include <filesystem>
#include <string_view>

#include "probecal/core/error.hpp"

namespace probecal {

class FileBuffer {
 public:
  FileBuffer() = default;
  FileBuffer(FileBuffer&& other) noexcept;
  FileBuffer& operator=(FileBuffer&& other) noexcept;
  FileBuffer(const FileBuffer&) = delete;
  FileBuffer& operator=(const FileBuffer&) = delete;
  ~FileBuffer();

  [[nodiscard]] std::string_view view() const { return {data_, size_}; }
  [[nodiscard]] std::size_t size() const { return size_; }

  // The file's bytes (regular files, pipes and files whose size the kernel does not report, such
  // as /proc). Errors name the file, as ReadFileBytes's do.
  static Result<FileBuffer> Read(const std::filesystem::path& path);

 private:
  [[nodiscard]] bool Reserve(std::size_t capacity);
  char* data_ = nullptr;
  std::size_t size_ = 0, capacity_ = 0;
};

}  // namespace probecal
