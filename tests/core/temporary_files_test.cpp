// Issue 17: an output interrupted by a signal leaves nothing behind. Each case runs the writer in
// a forked child that is killed (or kills itself) before the commit; the parent checks the folder
// is as it was. Also the output checks: devices, FIFOs, folders, links and inputs.
#include "probecal/core/temporary_files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>

#include "probecal/core/file_io.hpp"

namespace probecal {
namespace {

namespace fs = std::filesystem;

class Folder {
 public:
  Folder() {
    path_ = fs::temp_directory_path() /
            ("probecal_tmpfiles_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~Folder() { fs::remove_all(path_); }
  [[nodiscard]] const fs::path& path() const { return path_; }
  [[nodiscard]] int Entries() const {
    return static_cast<int>(std::distance(fs::directory_iterator(path_), fs::directory_iterator()));
  }

 private:
  fs::path path_;
};

// Runs `body` in a child process and returns its wait status.
template <class Body>
int InChild(Body body) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    body();
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

TEST(TemporaryOutput, SigkillBeforeCommitLeavesNothing) {
  const Folder dir;
  const fs::path target = dir.path() / "out.csv";
  const int status = InChild([&] {
    TemporaryOutput tmp;
    if (!tmp.Create(target)) ::_exit(3);
    const std::string bytes(1 << 20, 'x');
    if (::write(tmp.fd(), bytes.data(), bytes.size()) < 0) ::_exit(4);
    ::raise(SIGKILL);  // mid-write, as a user's kill -9
  });
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGKILL);
  EXPECT_EQ(dir.Entries(), 0) << "an unnamed O_TMPFILE has nothing to leave";
}

TEST(TemporaryPath, SigtermBeforeCommitRemovesTheTemporary) {
  const Folder dir;
  const fs::path target = dir.path() / "wind.nc";
  const int status = InChild([&] {
    RemoveTemporariesOnSignals();
    TemporaryPath tmp;
    auto path = tmp.Create(target);
    if (!path) ::_exit(3);
    std::ofstream(*path) << "half a NetCDF file";
    ::raise(SIGTERM);
    ::_exit(5);  // not reached: the handler ends the process as SIGTERM would
  });
  ASSERT_TRUE(WIFSIGNALED(status)) << "exit " << WEXITSTATUS(status);
  EXPECT_EQ(WTERMSIG(status), SIGTERM);
  EXPECT_EQ(dir.Entries(), 0);
}

TEST(TemporaryPath, CommitReplacesTheTargetAndUnlists) {
  const Folder dir;
  const fs::path target = dir.path() / "cal.mat";
  std::ofstream(target) << "old";
  {
    TemporaryPath tmp;
    auto path = tmp.Create(target);
    ASSERT_TRUE(path);
    std::ofstream(*path) << "new";
    ASSERT_TRUE(tmp.Commit());
  }
  EXPECT_EQ(ReadFileBytes(target).value(), "new");
  EXPECT_EQ(dir.Entries(), 1);
}

TEST(OutputPath, RefusesDevicesFifosFoldersAndInputs) {
  const Folder dir;
  const fs::path input = dir.path() / "in.csv";
  std::ofstream(input) << "P1\n";
  const fs::path inputs[] = {input};
  // A FIFO and a folder are refused, and stay.
  const fs::path fifo = dir.path() / "pipe.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  auto f = CheckOutputPath(fifo);
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().code, ErrorCode::kInvalidArgument);
  EXPECT_FALSE(WriteFileAtomically(fifo, "x"));
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_FALSE(CheckOutputPath(dir.path()));
  // /dev/null is a character device: never renamed over.
  EXPECT_FALSE(CheckOutputPath("/dev/null"));
  EXPECT_FALSE(WriteFileAtomically("/dev/null", "x"));
  struct stat st {};
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  // A device node made here (needs root: skipped otherwise).
  const fs::path node = dir.path() / "null";
  if (::mknod(node.c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0) {
    EXPECT_FALSE(WriteFileAtomically(node, "x"));
    ASSERT_EQ(::lstat(node.c_str(), &st), 0);
    EXPECT_TRUE(S_ISCHR(st.st_mode));
  }
  // The input itself, by another spelling, by a hard link and by a symbolic link.
  EXPECT_FALSE(CheckOutputPath(input, inputs));
  EXPECT_FALSE(CheckOutputPath(dir.path() / "." / "in.csv", inputs));
  fs::create_hard_link(input, dir.path() / "hard.csv");
  EXPECT_FALSE(CheckOutputPath(dir.path() / "hard.csv", inputs));
  fs::create_symlink("in.csv", dir.path() / "soft.csv");
  auto s = CheckOutputPath(dir.path() / "soft.csv", inputs);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("would replace an input"), std::string::npos);
  // A missing folder; a fine new file.
  EXPECT_FALSE(CheckOutputPath(dir.path() / "no" / "out.csv"));
  EXPECT_TRUE(CheckOutputPath(dir.path() / "out.csv", inputs));
  EXPECT_EQ(ReadFileBytes(input).value(), "P1\n");
}

TEST(OutputPath, ASymbolicLinkIsWrittenThroughAndKept) {
  const Folder dir;
  std::ofstream(dir.path() / "target.csv") << "old";
  fs::create_symlink("target.csv", dir.path() / "link.csv");
  ASSERT_TRUE(WriteFileAtomically(dir.path() / "link.csv", "new"));
  EXPECT_TRUE(fs::is_symlink(dir.path() / "link.csv"));
  EXPECT_EQ(ReadFileBytes(dir.path() / "target.csv").value(), "new");
  EXPECT_EQ(dir.Entries(), 2);
}

TEST(InputKind, DevicesAreRefusedAndDocumentsCapped) {
  auto zero = ReadFileBytes("/dev/zero");
  ASSERT_FALSE(zero);
  EXPECT_NE(zero.error().message.find("device"), std::string::npos);
  const Folder dir;
  const fs::path big = dir.path() / "big.json";
  { std::ofstream(big) << std::string(3 << 20, ' '); }
  auto capped = ReadFileBytes(big, std::size_t{2} << 20);
  ASSERT_FALSE(capped);
  EXPECT_EQ(capped.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(capped.error().message.find("MiB"), std::string::npos);
  EXPECT_TRUE(ReadFileBytes(big, std::size_t{4} << 20));
  EXPECT_TRUE(ReadFileBytes(big, std::size_t{3} << 20));  // exactly the limit is within it
}

}  // namespace
}  // namespace probecal
