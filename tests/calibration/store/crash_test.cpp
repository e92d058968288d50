// Crash safety: a process writing points is killed with SIGKILL at an arbitrary moment. Every
// point whose commit had returned is in the database afterwards, complete with its channels and
// raw samples, and the database is intact (WAL with synchronous=NORMAL survives process crashes).
#include <gtest/gtest.h>

#include <csignal>

#include <sys/wait.h>
#include <unistd.h>

#include "probecal/calibration/probe_store.hpp"
#include "store_test_support.hpp"

namespace probecal::calibration {
namespace {

using store_test::OpenStore;
using store_test::TempDir;

// The child: commit points forever, reporting each committed index on `fd`.
[[noreturn]] void CommitUntilKilled(const std::filesystem::path& path, std::int64_t sweep_id,
                                    int fd) {
  auto store = ProbeStore::Open(path);
  if (!store) ::_exit(2);
  const RawSamples raw = store_test::SampleRaw(256);
  for (int i = 0; i < 100000; ++i) {
    if (!store->CommitPoint(sweep_id, store_test::SamplePoint(i), &raw)) ::_exit(3);
    if (::write(fd, &i, sizeof i) != static_cast<ssize_t>(sizeof i)) ::_exit(4);
  }
  ::_exit(0);
}

TEST(ProbeStoreCrash, CommittedPointsSurviveSigkill) {
  TempDir dir;
  const auto path = dir.path() / "library.db";
  std::int64_t sweep_id = 0;
  {
    ProbeStore store = OpenStore(path);
    auto probe = store.AddProbe(store_test::Probe("Kirk"));
    ASSERT_TRUE(probe);
    SweepRecord sweep;
    sweep.probe_id = probe->id;
    sweep.source = "rig";
    auto s = store.CreateSweep(sweep);
    ASSERT_TRUE(s);
    sweep_id = s->id;
  }
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(fds[0]);
    CommitUntilKilled(path, sweep_id, fds[1]);
  }
  ::close(fds[1]);
  int acknowledged = -1;
  for (int got = 0; got < 40;) {
    int index = 0;
    const ssize_t n = ::read(fds[0], &index, sizeof index);
    if (n != static_cast<ssize_t>(sizeof index)) break;
    acknowledged = index;
    ++got;
  }
  ::kill(child, SIGKILL);  // in the middle of whatever commit comes next
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ::close(fds[0]);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the writer stopped by itself: status " << status;
  ASSERT_EQ(acknowledged, 39);

  ProbeStore store = OpenStore(path);
  auto integrity = store.IntegrityCheck();
  ASSERT_TRUE(integrity);
  EXPECT_EQ(*integrity, "ok");
  auto indices = store.CommittedIndices(sweep_id);
  ASSERT_TRUE(indices);
  ASSERT_GE(indices->size(), 40U);
  for (int i = 0; i < static_cast<int>(indices->size()); ++i) EXPECT_EQ((*indices)[i], i);
  auto points = store.LoadPoints(sweep_id);
  ASSERT_TRUE(points);
  for (const SweepPoint& p : *points) {
    store_test::ExpectSamePoint(p, store_test::SamplePoint(p.index));
    auto raw = store.LoadRawSamples(sweep_id, p.index);
    ASSERT_TRUE(raw) << "point " << p.index << ": " << raw.error().ToString();
    EXPECT_EQ(raw->pa[0].size(), 256U);
  }
}

}  // namespace
}  // namespace probecal::calibration
