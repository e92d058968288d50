// Sweeps and their points in the probe library: exact round trips of points (NaN fields, absent
// roles) and raw samples, refusal of a second commit of an index, resume information, status,
// zero readings, rig configurations, and caller-scoped transactions.
#include <gtest/gtest.h>

#include <cstring>
#include <optional>

#include "probecal/calibration/probe_store.hpp"
#include "store_test_support.hpp"

namespace probecal::calibration {
namespace {

using store_test::OpenStore;
using store_test::RawDb;
using store_test::SamplePoint;
using store_test::SampleRaw;
using store_test::TempDir;

class ProbeStoreSweeps : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = dir_.path() / "library.db";
    store_.emplace(OpenStore(path_));
    auto probe = store_->AddProbe(store_test::Probe("Kirk", "16328-11"));
    ASSERT_TRUE(probe) << probe.error().ToString();
    probe_id_ = probe->id;
    SweepRecord sweep;
    sweep.probe_id = probe_id_;
    sweep.plan_json = R"({"grid":{"pitch":[-10,10,5],"yaw":[-10,10,5]}})";
    sweep.conditions_json = R"({"q_pa":600,"seed":7})";
    sweep.source = "rig";
    sweep.planned_points = 25;
    auto created = store_->CreateSweep(sweep);
    ASSERT_TRUE(created) << created.error().ToString();
    sweep_id_ = created->id;
  }

  ProbeStore& store() { return *store_; }

  TempDir dir_;
  std::filesystem::path path_;
  std::optional<ProbeStore> store_;
  std::int64_t probe_id_ = 0;
  std::int64_t sweep_id_ = 0;
};

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  return a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST_F(ProbeStoreSweeps, PointAndRawSamplesRoundTripExactly) {
  const SweepPoint point = SamplePoint(4);
  const RawSamples raw = SampleRaw(37);
  ASSERT_TRUE(store().CommitPoint(sweep_id_, point, &raw));
  SweepPoint bare;  // defaults everywhere: NaN stage and flow angles, no channels
  bare.index = 5;
  ASSERT_TRUE(store().CommitPoint(sweep_id_, bare, nullptr));

  auto points = store().LoadPoints(sweep_id_);
  ASSERT_TRUE(points) << points.error().ToString();
  ASSERT_EQ(points->size(), 2U);
  store_test::ExpectSamePoint((*points)[0], point);
  store_test::ExpectSamePoint((*points)[1], bare);
  EXPECT_TRUE(std::isnan((*points)[0].measured_yaw_deg));
  EXPECT_EQ((*points)[0].channels[2].n, 0);  // P3 absent
  EXPECT_TRUE(std::isnan((*points)[0].channels[2].mean));

  auto back = store().LoadRawSamples(sweep_id_, 4);
  ASSERT_TRUE(back) << back.error().ToString();
  EXPECT_EQ(back->rate_hz, raw.rate_hz);
  EXPECT_EQ(back->first_frame, raw.first_frame);
  for (int r = 0; r < traverse::kChannelRoleCount; ++r) {
    EXPECT_TRUE(SameBits(back->pa[r], raw.pa[r])) << "role " << r;
  }
  EXPECT_TRUE(back->pa[5].empty() && back->pa[6].empty() && back->pa[8].empty());
  EXPECT_TRUE(std::isnan(back->pa[2][1]));
  EXPECT_TRUE(std::signbit(back->pa[3][0]));

  auto none = store().LoadRawSamples(sweep_id_, 5);
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find("has no raw samples"), std::string::npos);
  EXPECT_FALSE(store().LoadRawSamples(sweep_id_, 6));

  // Stored as documented: NaN as NULL, absent roles as no rows, one blob per point.
  RawDb db(path_);
  EXPECT_EQ(db.Integer("SELECT count(*) FROM sweep_points WHERE measured_yaw_deg IS NULL"), 2);
  EXPECT_EQ(db.Integer("SELECT count(*) FROM point_channels"), 7);
  EXPECT_EQ(db.Integer("SELECT frames FROM raw_samples"), 37);
  EXPECT_EQ(db.Text("SELECT kind FROM sweep_points WHERE point_index = 4"), "grid");
}

TEST_F(ProbeStoreSweeps, SecondCommitOfAnIndexIsRefusedAndChangesNothing) {
  const SweepPoint point = SamplePoint(3);
  ASSERT_TRUE(store().CommitPoint(sweep_id_, point, nullptr));
  SweepPoint other = SamplePoint(3);
  other.alpha_deg = 99.0;
  other.channels[0].mean = -1.0;
  const RawSamples raw = SampleRaw(8);
  const Status again = store().CommitPoint(sweep_id_, other, &raw);
  ASSERT_FALSE(again);
  EXPECT_EQ(again.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(again.error().ToString().find("commit point 3 of sweep"), std::string::npos)
      << again.error().ToString();
  EXPECT_NE(again.error().message.find("already committed"), std::string::npos);

  auto points = store().LoadPoints(sweep_id_);
  ASSERT_TRUE(points);
  ASSERT_EQ(points->size(), 1U);
  store_test::ExpectSamePoint(points->front(), point);
  EXPECT_FALSE(store().LoadRawSamples(sweep_id_, 3));  // the refused commit's blob is not there
  RawDb db(path_);
  EXPECT_EQ(db.Integer("SELECT count(*) FROM raw_samples"), 0);
  EXPECT_EQ(db.Integer("SELECT count(*) FROM point_channels"), 7);
}

TEST_F(ProbeStoreSweeps, CommittedIndicesAreAscending) {
  auto empty = store().CommittedIndices(sweep_id_);
  ASSERT_TRUE(empty);
  EXPECT_TRUE(empty->empty());
  for (int i : {7, 0, 12, 3}) ASSERT_TRUE(store().CommitPoint(sweep_id_, SamplePoint(i), nullptr));
  auto indices = store().CommittedIndices(sweep_id_);
  ASSERT_TRUE(indices);
  EXPECT_EQ(*indices, (std::vector<int>{0, 3, 7, 12}));
  auto points = store().LoadPoints(sweep_id_);
  ASSERT_TRUE(points);
  ASSERT_EQ(points->size(), 4U);
  EXPECT_EQ((*points)[3].index, 12);
  EXPECT_FALSE(store().CommittedIndices(sweep_id_ + 100));
  EXPECT_FALSE(store().CommitPoint(sweep_id_ + 100, SamplePoint(0), nullptr));
  SweepPoint negative = SamplePoint(0);
  negative.index = -1;
  EXPECT_FALSE(store().CommitPoint(sweep_id_, negative, nullptr));
}

TEST_F(ProbeStoreSweeps, StatusUpdatesKeepTheSweepAndTouchUpdatedTime) {
  auto planned = store().GetSweep(sweep_id_);
  ASSERT_TRUE(planned);
  EXPECT_EQ(planned->status, SweepStatus::kPlanned);
  EXPECT_EQ(planned->plan_json, R"({"grid":{"pitch":[-10,10,5],"yaw":[-10,10,5]}})");
  EXPECT_EQ(planned->conditions_json, R"({"q_pa":600,"seed":7})");
  EXPECT_EQ(planned->planned_points, 25);
  EXPECT_FALSE(planned->rig_config_id);
  EXPECT_EQ(planned->created_utc, planned->updated_utc);
  EXPECT_EQ(planned->created_utc.size(), std::string("2026-12-12T14:00:00.000Z").size());

  ASSERT_TRUE(store().SetSweepStatus(sweep_id_, SweepStatus::kRunning));
  ASSERT_TRUE(
      store().SetSweepStatus(sweep_id_, SweepStatus::kInterrupted, "motion timeout on yaw"));
  auto s = store().GetSweep(sweep_id_);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->status, SweepStatus::kInterrupted);
  EXPECT_EQ(s->status_message, "motion timeout on yaw");
  EXPECT_EQ(s->created_utc, planned->created_utc);
  EXPECT_GE(s->updated_utc, planned->updated_utc);  // ISO 8601 UTC text sorts as time
  EXPECT_EQ(ToString(s->status), "interrupted");

  // updated_utc is set by the update itself (no sleep needed to see it written).
  RawDb db(path_);
  ASSERT_TRUE(db.Exec("UPDATE sweeps SET updated_utc = '2000-01-01T00:00:00.000Z'"));
  ASSERT_TRUE(store().SetSweepStatus(sweep_id_, SweepStatus::kComplete));
  auto done = store().GetSweep(sweep_id_);
  ASSERT_TRUE(done);
  EXPECT_EQ(done->status, SweepStatus::kComplete);
  EXPECT_EQ(done->status_message, "");
  EXPECT_GT(done->updated_utc, "2000-01-01T00:00:00.000Z");

  auto list = store().ListSweeps(probe_id_);
  ASSERT_TRUE(list);
  ASSERT_EQ(list->size(), 1U);
  EXPECT_EQ(list->front().id, sweep_id_);
  EXPECT_FALSE(store().GetSweep(sweep_id_ + 1));
}

TEST_F(ProbeStoreSweeps, SweepsNeedAnExistingProbeAndRigConfig) {
  SweepRecord orphan;
  orphan.probe_id = probe_id_ + 10;
  auto no_probe = store().CreateSweep(orphan);
  ASSERT_FALSE(no_probe);
  EXPECT_NE(no_probe.error().message.find("no probe id"), std::string::npos);
  SweepRecord no_rig;
  no_rig.probe_id = probe_id_;
  no_rig.rig_config_id = 12345;
  EXPECT_FALSE(store().CreateSweep(no_rig));

  auto rig = store().AddRigConfig("lab", R"({"motion": {"port": "tty:/dev/pts/3"}, "q": 1})");
  ASSERT_TRUE(rig) << rig.error().ToString();
  SweepRecord with_rig;
  with_rig.probe_id = probe_id_;
  with_rig.rig_config_id = *rig;
  auto s = store().CreateSweep(with_rig);
  ASSERT_TRUE(s);
  auto back = store().GetSweep(s->id);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->rig_config_id, *rig);
}

TEST_F(ProbeStoreSweeps, RigConfigsAreStoredOncePerContent) {
  const std::string text = R"({"motion": {"port": "tty:/dev/pts/3"}, "q": 1})";
  auto a = store().AddRigConfig("lab", text);
  auto b = store().AddRigConfig("lab copy",
                                "{\n  \"q\": 1,\n  \"motion\": {\"port\": \"tty:/dev/pts/3\"}\n}");
  auto c = store().AddRigConfig("other", R"({"motion": {"port": "tcp:rig:5000"}, "q": 1})");
  ASSERT_TRUE(a && b && c);
  EXPECT_EQ(*a, *b);
  EXPECT_NE(*a, *c);
  auto json = store().RigConfigJson(*a);
  ASSERT_TRUE(json);
  EXPECT_EQ(*json, text);
  auto bad = store().AddRigConfig("broken", "{\"q\": ");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, ErrorCode::kParse);
  EXPECT_FALSE(store().RigConfigJson(*c + 1));
  RawDb db(path_);
  EXPECT_EQ(db.Integer("SELECT count(*) FROM rig_configs"), 2);
}

TEST_F(ProbeStoreSweeps, ZeroReadingsRoundTrip) {
  ZeroReading before;
  before.when = ZeroReading::When::kBefore;
  before.taken_ns = 1000;
  before.offsets[0] = {0.25, 0.01, 0.001, 500, 2};
  before.offsets[5] = {-1.5, kNaN, kNaN, 500, 0};
  ZeroReading after;
  after.when = ZeroReading::When::kAfter;
  after.taken_ns = 9000;  // no offsets at all: kept as a reading with defaults
  ASSERT_TRUE(store().SaveZero(sweep_id_, after));
  ASSERT_TRUE(store().SaveZero(sweep_id_, before));
  auto zeros = store().LoadZeros(sweep_id_);
  ASSERT_TRUE(zeros) << zeros.error().ToString();
  ASSERT_EQ(zeros->size(), 2U);
  EXPECT_EQ((*zeros)[0].when, ZeroReading::When::kBefore);
  EXPECT_EQ((*zeros)[0].taken_ns, 1000);
  EXPECT_EQ((*zeros)[1].when, ZeroReading::When::kAfter);
  for (int r = 0; r < traverse::kChannelRoleCount; ++r) {
    store_test::ExpectSameStats((*zeros)[0].offsets[r], before.offsets[r], r);
    store_test::ExpectSameStats((*zeros)[1].offsets[r], after.offsets[r], r);
  }
  EXPECT_FALSE(store().SaveZero(sweep_id_ + 1, before));
}

TEST_F(ProbeStoreSweeps, DamagedRawBlobIsAnErrorNotACrash) {
  const RawSamples raw = SampleRaw(10);
  ASSERT_TRUE(store().CommitPoint(sweep_id_, SamplePoint(0), &raw));
  RawDb db(path_);
  ASSERT_TRUE(db.Exec("UPDATE raw_samples SET data = substr(data, 1, 60)"));
  auto back = store().LoadRawSamples(sweep_id_, 0);
  ASSERT_FALSE(back);
  EXPECT_EQ(back.error().code, ErrorCode::kParse);
  EXPECT_NE(back.error().ToString().find(path_.string()), std::string::npos);
  ASSERT_TRUE(db.Exec("UPDATE raw_samples SET data = x'00'"));
  EXPECT_FALSE(store().LoadRawSamples(sweep_id_, 0));
}

TEST_F(ProbeStoreSweeps, RunInTransactionIsAllOrNothing) {
  const Status failed = store().RunInTransaction([&]() -> Status {
    for (int i = 0; i < 5; ++i) {
      if (auto ok = store().CommitPoint(sweep_id_, SamplePoint(i), nullptr); !ok) return ok;
    }
    if (auto ok = store().SetSweepStatus(sweep_id_, SweepStatus::kComplete); !ok) return ok;
    return MakeError(ErrorCode::kCancelled, "stop");
  });
  ASSERT_FALSE(failed);
  EXPECT_EQ(failed.error().message, "stop");
  auto indices = store().CommittedIndices(sweep_id_);
  ASSERT_TRUE(indices);
  EXPECT_TRUE(indices->empty());
  EXPECT_EQ(store().GetSweep(sweep_id_)->status, SweepStatus::kPlanned);

  // A failing inner call rolls back only itself; the work decides about the rest.
  const Status kept = store().RunInTransaction([&]() -> Status {
    if (auto ok = store().CommitPoint(sweep_id_, SamplePoint(0), nullptr); !ok) return ok;
    EXPECT_FALSE(store().CommitPoint(sweep_id_, SamplePoint(0), nullptr));
    return store().CommitPoint(sweep_id_, SamplePoint(1), nullptr);
  });
  ASSERT_TRUE(kept) << kept.error().ToString();
  EXPECT_EQ(*store().CommittedIndices(sweep_id_), (std::vector<int>{0, 1}));
}

}  // namespace
}  // namespace probecal::calibration
