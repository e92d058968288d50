#include "probecal/core/file_io.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>

#include "probecal/core/file_buffer.hpp"

namespace probecal {
namespace {

namespace fs = std::filesystem;

// A fresh directory under the system temp dir, removed with everything in it.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    const auto tag = std::to_string(rd()) + "_" +
                     std::to_string(std::chrono::steady_clock::now().time_since_epoch().count());
    path_ = fs::temp_directory_path() / ("probecal_file_io_test_" + tag);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  [[nodiscard]] const fs::path& path() const { return path_; }
  [[nodiscard]] int EntryCount() const {
    int n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(path_)) ++n;
    return n;
  }

 private:
  fs::path path_;
};

TEST(FileIo, WriteThenReadRoundTrip) {
  const TempDir dir;
  const fs::path file = dir.path() / "cal.json";
  std::string bytes = "line 1\r\nline 2\n";
  bytes.push_back('\0');
  bytes += "\xff binary tail";
  ASSERT_TRUE(WriteFileAtomically(file, bytes).has_value());
  auto read = ReadFileBytes(file);
  ASSERT_TRUE(read.has_value()) << read.error().ToString();
  EXPECT_EQ(*read, bytes);
  EXPECT_EQ(dir.EntryCount(), 1);  // no temporary left beside the target
}

TEST(FileIo, OverwriteReplacesWholeContentEvenWithNothing) {
  const TempDir dir;
  const fs::path file = dir.path() / "out.csv";
  ASSERT_TRUE(WriteFileAtomically(file, std::string(1000, 'a')).has_value());
  ASSERT_TRUE(WriteFileAtomically(file, "short").has_value());
  auto read = ReadFileBytes(file);
  ASSERT_TRUE(read.has_value());
  EXPECT_EQ(*read, "short");
  EXPECT_EQ(dir.EntryCount(), 1);
  ASSERT_TRUE(WriteFileAtomically(file, "").has_value());
  auto empty = ReadFileBytes(file);
  ASSERT_TRUE(empty.has_value());
  EXPECT_TRUE(empty->empty());
}

TEST(FileIo, ReadErrorsNameTheFile) {
  const TempDir dir;
  const fs::path missing = dir.path() / "missing.pcf";
  auto read = ReadFileBytes(missing);
  ASSERT_FALSE(read.has_value());
  EXPECT_EQ(read.error().code, ErrorCode::kIo);
  EXPECT_EQ(read.error().file, missing.string());
  EXPECT_NE(read.error().ToString().find("missing.pcf"), std::string::npos);

  auto directory = ReadFileBytes(dir.path());
  ASSERT_FALSE(directory.has_value());
  EXPECT_EQ(directory.error().code, ErrorCode::kIo);
}

// Both whole-file readers give every byte of files of any size, of files whose size the kernel
// does not report (/proc) and of pipes, and name the file in their errors.
TEST(FileIo, BothReadersGiveEveryByteOfAnyFile) {
  const TempDir dir;
  std::mt19937 rng(24);
  for (const std::size_t size : {std::size_t{0}, std::size_t{1}, std::size_t{4095},
                                 std::size_t{1} << 20, (std::size_t{3} << 20) + 17}) {
    std::string bytes(size, '\0');
    for (char& c : bytes) c = static_cast<char>(rng());
    const fs::path file = dir.path() / ("f" + std::to_string(size));
    ASSERT_TRUE(WriteFileAtomically(file, bytes).has_value());
    auto a = ReadFileBytes(file);
    ASSERT_TRUE(a.has_value()) << size;
    EXPECT_EQ(*a, bytes) << size;
    auto b = FileBuffer::Read(file);
    ASSERT_TRUE(b.has_value()) << size;
    EXPECT_EQ(b->view(), bytes) << size;
    EXPECT_EQ(b->size(), size);
  }
  // Size 0 in stat, content when read.
  auto a = ReadFileBytes("/proc/self/status");
  auto b = FileBuffer::Read("/proc/self/status");
  ASSERT_TRUE(a.has_value() && b.has_value());
  EXPECT_NE(a->find("Name:"), std::string::npos);
  EXPECT_NE(b->view().find("Name:"), std::string_view::npos);
  // A pipe: 2.5 MB written by another thread (more than the first buffer of 1 MB).
  const fs::path fifo = dir.path() / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string big((std::size_t{5} << 19) + 3, 'p');
  std::thread writer([&] {
    std::ofstream out(fifo, std::ios::binary);
    out << big;
  });
  auto piped = FileBuffer::Read(fifo);
  writer.join();
  ASSERT_TRUE(piped.has_value());
  EXPECT_EQ(piped->view(), big);
  // Moved, the buffer keeps its bytes and the source is empty.
  FileBuffer moved = std::move(*piped);
  EXPECT_EQ(moved.size(), big.size());
  EXPECT_EQ(piped->size(), 0U);  // NOLINT(bugprone-use-after-move): asserting the moved-from state
  // Errors name the file.
  auto missing = FileBuffer::Read(dir.path() / "missing.csv");
  ASSERT_FALSE(missing.has_value());
  EXPECT_EQ(missing.error().code, ErrorCode::kIo);
  EXPECT_NE(missing.error().ToString().find("missing.csv"), std::string::npos);
  auto directory = FileBuffer::Read(dir.path());
  ASSERT_FALSE(directory.has_value());
  EXPECT_NE(directory.error().message.find("directory"), std::string::npos);
}

TEST(FileIo, WriteIntoMissingDirectoryFailsCleanly) {
  const TempDir dir;
  const fs::path target = dir.path() / "no_such_dir" / "out.txt";
  auto status = WriteFileAtomically(target, "data");
  ASSERT_FALSE(status.has_value());
  EXPECT_EQ(status.error().code, ErrorCode::kIo);
  EXPECT_FALSE(fs::exists(target));
  EXPECT_EQ(dir.EntryCount(), 0);
}

TEST(FileIo, AFolderInPlaceOfTheTargetIsRefusedAndKept) {
  const TempDir dir;
  // A non-empty directory in place of the target: refused before anything is written.
  const fs::path target = dir.path() / "occupied";
  fs::create_directories(target / "child");
  auto status = WriteFileAtomically(target, "data");
  ASSERT_FALSE(status.has_value());
  EXPECT_EQ(status.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(status.error().message.find("folder"), std::string::npos);
  EXPECT_TRUE(fs::is_directory(target / "child"));
  EXPECT_EQ(dir.EntryCount(), 1);
}

}  // namespace
}  // namespace probecal
