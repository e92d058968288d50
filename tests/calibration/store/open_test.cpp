// Opening the probe library: creation and reopening, connection settings, refusal of files that
// are not probecal databases (foreign SQLite, text, newer schema) without touching them, the
// default location, integrity check, and two stores writing one file.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <future>
#include <thread>

#include "probecal/calibration/probe_store.hpp"
#include "probecal/core/file_io.hpp"
#include "store_test_support.hpp"

namespace probecal::calibration {
namespace {

using store_test::OpenStore;
using store_test::RawDb;
using store_test::TempDir;

constexpr std::int64_t kProbecalApplicationId = 0x5043414C;

TEST(ProbeStoreOpen, CreatesFolderAndReopensWithItsData) {
  TempDir dir;
  const auto path = dir.path() / "not" / "yet" / "library.db";
  {
    ProbeStore store = OpenStore(path);
    EXPECT_EQ(store.path(), path);
    EXPECT_EQ(store.schema_version(), 2);
    ProbeRecord kirk;
    kirk.name = "Kirk";
    kirk.serial = "16328-11";
    kirk.geometry = R"({"tip":"hemispherical","diameter_mm":3.2})";
    kirk.notes = "the lab's reference probe";
    auto added = store.AddProbe(kirk);
    ASSERT_TRUE(added) << added.error().ToString();
    EXPECT_GT(added->id, 0);
    EXPECT_FALSE(added->created_utc.empty());
  }
  ASSERT_TRUE(std::filesystem::exists(path));
  ProbeStore again = OpenStore(path);
  EXPECT_EQ(again.schema_version(), 2);
  auto kirk = again.FindProbe("Kirk");
  ASSERT_TRUE(kirk) << kirk.error().ToString();
  EXPECT_EQ(kirk->serial, "16328-11");
  EXPECT_EQ(kirk->holes, 5);
  EXPECT_EQ(kirk->notes, "the lab's reference probe");
  EXPECT_EQ(kirk->geometry, R"({"tip":"hemispherical","diameter_mm":3.2})");

  RawDb raw(path);
  EXPECT_EQ(raw.Integer("PRAGMA user_version"), 2);
  EXPECT_EQ(raw.Integer("PRAGMA application_id"), kProbecalApplicationId);
}

TEST(ProbeStoreOpen, ConnectionUsesWalForeignKeysAndBusyTimeout) {
  TempDir dir;
  ProbeStore store = OpenStore(dir.path() / "p.db");
  auto s = store.Settings();
  ASSERT_TRUE(s) << s.error().ToString();
  EXPECT_EQ(s->journal_mode, "wal");
  EXPECT_TRUE(s->foreign_keys);
  EXPECT_EQ(s->synchronous, 1);  // NORMAL
  EXPECT_EQ(s->busy_timeout_ms, 5000);
  EXPECT_EQ(s->user_version, 2);
  EXPECT_EQ(s->application_id, kProbecalApplicationId);
  // WAL is a property of the file: another connection sees it too.
  RawDb raw(dir.path() / "p.db");
  EXPECT_EQ(raw.Text("PRAGMA journal_mode"), "wal");
}

TEST(ProbeStoreOpen, ForeignKeysCascadeFromProbes) {
  TempDir dir;
  const auto path = dir.path() / "p.db";
  ProbeStore store = OpenStore(path);
  auto probe = store.AddProbe(store_test::Probe("Kirk"));
  ASSERT_TRUE(probe);
  SweepRecord sweep;
  sweep.probe_id = probe->id;
  sweep.source = "rig";
  auto s = store.CreateSweep(sweep);
  ASSERT_TRUE(s);
  ASSERT_TRUE(store.CommitPoint(s->id, store_test::SamplePoint(0), nullptr));
  RawDb raw(path);
  ASSERT_TRUE(raw.Exec("PRAGMA foreign_keys = ON; DELETE FROM probes"));
  EXPECT_EQ(raw.Integer("SELECT count(*) FROM sweep_points"), 0);
  EXPECT_EQ(raw.Integer("SELECT count(*) FROM point_channels"), 0);
  auto integrity = store.IntegrityCheck();
  ASSERT_TRUE(integrity);
  EXPECT_EQ(*integrity, "ok");
}

TEST(ProbeStoreOpen, RefusesAForeignSqliteFileUntouched) {
  TempDir dir;
  const auto path = dir.path() / "someone-elses.db";
  {
    RawDb raw(path);
    raw.Exec(
        "CREATE TABLE photos (id INTEGER PRIMARY KEY, name TEXT); "
        "INSERT INTO photos (name) VALUES ('cat.jpg')");
  }
  auto before = ReadFileBytes(path);
  ASSERT_TRUE(before);
  auto store = ProbeStore::Open(path);
  ASSERT_FALSE(store);
  const std::string message = store.error().ToString();
  EXPECT_NE(message.find(path.string() + ": not a probecal database"), std::string::npos)
      << message;
  auto after = ReadFileBytes(path);
  ASSERT_TRUE(after);
  EXPECT_EQ(*before, *after) << "the foreign file was modified";
  EXPECT_FALSE(std::filesystem::exists(path.string() + "-wal"));
}

TEST(ProbeStoreOpen, RefusesATextFileNamingIt) {
  TempDir dir;
  const auto path = dir.path() / "notes.txt";
  std::string text;
  for (int i = 0; i < 40; ++i) text += "Theta[deg]\tPhi[deg]\tP1[Torr] this is not a database\n";
  ASSERT_TRUE(WriteFileAtomically(path, text));
  auto store = ProbeStore::Open(path);
  ASSERT_FALSE(store);
  EXPECT_EQ(store.error().file, path.string());
  const std::string message = store.error().ToString();
  EXPECT_EQ(message.rfind(path.string() + ": ", 0), 0U) << message;
  EXPECT_NE(message.find("not an SQLite database"), std::string::npos) << message;
  auto after = ReadFileBytes(path);
  ASSERT_TRUE(after);
  EXPECT_EQ(*after, text);
}

TEST(ProbeStoreOpen, RefusesANewerSchemaNamingBothVersions) {
  TempDir dir;
  const auto path = dir.path() / "future.db";
  { ProbeStore store = OpenStore(path); }
  {
    RawDb raw(path);
    ASSERT_TRUE(raw.Exec("PRAGMA user_version = 7"));
  }
  auto store = ProbeStore::Open(path);
  ASSERT_FALSE(store);
  EXPECT_EQ(store.error().code, ErrorCode::kUnsupported);
  const std::string message = store.error().ToString();
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  EXPECT_NE(message.find("schema version 7"), std::string::npos) << message;
  EXPECT_NE(message.find("supports (2)"), std::string::npos) << message;
  RawDb raw(path);
  EXPECT_EQ(raw.Integer("PRAGMA user_version"), 7);
}

TEST(ProbeStoreOpen, ErrorsNameTheDatabaseAndTheOperation) {
  TempDir dir;
  const auto path = dir.path() / "p.db";
  ProbeStore store = OpenStore(path);
  ASSERT_TRUE(store.AddProbe(store_test::Probe("Kirk")));
  auto again = store.AddProbe(store_test::Probe("Kirk"));
  ASSERT_FALSE(again);
  EXPECT_EQ(again.error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(again.error().ToString(), path.string() + ": add probe 'Kirk': already exists");
  auto spock = store.FindProbe("Spock");
  ASSERT_FALSE(spock);
  EXPECT_EQ(spock.error().message, "no probe 'Spock'");
  EXPECT_EQ(spock.error().file, path.string());
  auto status = store.SetSweepStatus(42, SweepStatus::kRunning);
  ASSERT_FALSE(status);
  EXPECT_NE(status.error().ToString().find("set the status of sweep 42"), std::string::npos);
}

TEST(ProbeStoreOpen, ListsProbesByName) {
  TempDir dir;
  ProbeStore store = OpenStore(dir.path() / "p.db");
  ASSERT_TRUE(store.AddProbe(store_test::Probe("Spock", "16328-8")));
  ASSERT_TRUE(store.AddProbe(store_test::Probe("Kirk", "16328-11")));
  auto probes = store.ListProbes();
  ASSERT_TRUE(probes);
  ASSERT_EQ(probes->size(), 2U);
  EXPECT_EQ((*probes)[0].name, "Kirk");
  EXPECT_EQ((*probes)[1].name, "Spock");
  auto by_id = store.GetProbe((*probes)[1].id);
  ASSERT_TRUE(by_id);
  EXPECT_EQ(by_id->serial, "16328-8");
  EXPECT_FALSE(store.AddProbe(store_test::Probe("")));
}

TEST(ProbeStoreOpen, DefaultPathHonoursXdgDataHome) {
  const char* old_xdg = std::getenv("XDG_DATA_HOME");
  const char* old_home = std::getenv("HOME");
  const std::string saved_xdg = old_xdg ? old_xdg : "";
  const std::string saved_home = old_home ? old_home : "";

  ::setenv("HOME", "/home/tester", 1);
  ::setenv("XDG_DATA_HOME", "/data/xdg", 1);
  EXPECT_EQ(ProbeStore::DefaultPath(), std::filesystem::path("/data/xdg/probecal/probecal.db"));
  ::setenv("XDG_DATA_HOME", "relative/dir", 1);  // not absolute: ignored, as the spec says
  EXPECT_EQ(ProbeStore::DefaultPath(),
            std::filesystem::path("/home/tester/.local/share/probecal/probecal.db"));
  ::unsetenv("XDG_DATA_HOME");
  EXPECT_EQ(ProbeStore::DefaultPath(),
            std::filesystem::path("/home/tester/.local/share/probecal/probecal.db"));

  if (old_xdg) ::setenv("XDG_DATA_HOME", saved_xdg.c_str(), 1);
  if (old_home) {
    ::setenv("HOME", saved_home.c_str(), 1);
  } else {
    ::unsetenv("HOME");
  }
}

TEST(ProbeStoreOpen, IntegrityCheckIsOk) {
  TempDir dir;
  ProbeStore store = OpenStore(dir.path() / "p.db");
  auto integrity = store.IntegrityCheck();
  ASSERT_TRUE(integrity) << integrity.error().ToString();
  EXPECT_EQ(*integrity, "ok");
}

TEST(ProbeStoreOpen, IsMovable) {
  TempDir dir;
  ProbeStore a = OpenStore(dir.path() / "a.db");
  ProbeStore b = OpenStore(dir.path() / "b.db");
  ASSERT_TRUE(a.AddProbe(store_test::Probe("Kirk")));
  b = std::move(a);
  EXPECT_EQ(b.path(), dir.path() / "a.db");
  EXPECT_TRUE(b.FindProbe("Kirk"));
  ProbeStore c(std::move(b));
  EXPECT_TRUE(c.FindProbe("Kirk"));
}

// A second writer waits for the first one's transaction (busy timeout) instead of failing with
// "database is locked".
TEST(ProbeStoreOpen, SecondWriterWaitsForTheLock) {
  TempDir dir;
  const auto path = dir.path() / "shared.db";
  ProbeStore first = OpenStore(path);
  auto probe = first.AddProbe(store_test::Probe("Kirk"));
  ASSERT_TRUE(probe);
  SweepRecord sweep;
  sweep.probe_id = probe->id;
  sweep.source = "rig";
  auto s = first.CreateSweep(sweep);
  ASSERT_TRUE(s);

  RawDb holder(path);
  ASSERT_TRUE(holder.Exec("BEGIN IMMEDIATE"));  // holds the write lock
  auto commit = std::async(std::launch::async, [&] {
    ProbeStore second = OpenStore(path);  // opening needs no write lock
    return second.CommitPoint(s->id, store_test::SamplePoint(1), nullptr);
  });
  // Not done while the lock is held: it waits rather than failing at once.
  EXPECT_EQ(commit.wait_for(std::chrono::milliseconds(200)), std::future_status::timeout);
  ASSERT_TRUE(holder.Exec("COMMIT"));
  const Status ok = commit.get();
  EXPECT_TRUE(ok) << ok.error().ToString();
  auto indices = first.CommittedIndices(s->id);
  ASSERT_TRUE(indices);
  EXPECT_EQ(*indices, std::vector<int>{1});
}

TEST(ProbeStoreOpen, TwoStoresWriteOneFileConcurrently) {
  TempDir dir;
  const auto path = dir.path() / "shared.db";
  ProbeStore setup = OpenStore(path);
  auto probe = setup.AddProbe(store_test::Probe("Kirk"));
  ASSERT_TRUE(probe);
  std::vector<std::int64_t> sweeps;
  for (int k = 0; k < 2; ++k) {
    SweepRecord sweep;
    sweep.probe_id = probe->id;
    sweep.source = "rig";
    auto s = setup.CreateSweep(sweep);
    ASSERT_TRUE(s);
    sweeps.push_back(s->id);
  }
  constexpr int kPoints = 150;
  auto writer = [&](std::int64_t sweep_id) -> std::string {
    auto store = ProbeStore::Open(path);
    if (!store) return store.error().ToString();
    const RawSamples raw = store_test::SampleRaw(64);
    for (int i = 0; i < kPoints; ++i) {
      if (auto ok = store->CommitPoint(sweep_id, store_test::SamplePoint(i), &raw); !ok) {
        return ok.error().ToString();
      }
      if (auto idx = store->CommittedIndices(sweep_id); !idx) return idx.error().ToString();
    }
    return {};
  };
  auto a = std::async(std::launch::async, writer, sweeps[0]);
  auto b = std::async(std::launch::async, writer, sweeps[1]);
  EXPECT_EQ(a.get(), "");
  EXPECT_EQ(b.get(), "");
  for (std::int64_t id : sweeps) {
    auto indices = setup.CommittedIndices(id);
    ASSERT_TRUE(indices);
    EXPECT_EQ(indices->size(), static_cast<std::size_t>(kPoints));
  }
  auto integrity = setup.IntegrityCheck();
  ASSERT_TRUE(integrity);
  EXPECT_EQ(*integrity, "ok");
}

}  // namespace
}  // namespace probecal::calibration
