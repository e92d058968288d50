// ProbeStore: committed sweep points, their per-channel statistics and raw samples. CommitPoint
// is the unit of crash safety: the point row, its channel rows and its raw-samples blob go in one
// transaction, so after a crash a point is either complete or absent, and a resumed sweep skips
// exactly the indices CommittedIndices returns.
#include <unordered_map>

#include "raw_codec.hpp"
#include "store_impl.hpp"

namespace probecal::calibration {

using store::Statement;
using store::Transaction;

namespace {

constexpr const char* kInsertPoint =
    "INSERT INTO sweep_points (sweep_id, point_index, pass, kind, pitch_deg, yaw_deg, "
    "measured_pitch_deg, measured_yaw_deg, alpha_deg, beta_deg, dynamic_pa, static_abs_pa, "
    "temperature_k, relative_humidity, density_kg_m3, speed_m_s, mach, reynolds, settle_s, "
    "dwell_s, started_ns, finished_ns, flags, missing_frames) VALUES (?1, ?2, ?3, ?4, ?5, ?6, "
    "?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19, ?20, ?21, ?22, ?23, ?24)";

constexpr const char* kSelectPoints =
    "SELECT id, point_index, pass, kind, pitch_deg, yaw_deg, measured_pitch_deg, "
    "measured_yaw_deg, alpha_deg, beta_deg, dynamic_pa, static_abs_pa, temperature_k, "
    "relative_humidity, density_kg_m3, speed_m_s, mach, reynolds, settle_s, dwell_s, started_ns, "
    "finished_ns, flags, missing_frames FROM sweep_points WHERE sweep_id = ?1 "
    "ORDER BY point_index";

void BindPoint(Statement& st, std::int64_t sweep_id, const SweepPoint& p) {
  const TunnelState& t = p.tunnel;
  st.Bind(1, sweep_id)
      .Bind(2, p.index)
      .Bind(3, p.pass)
      .Bind(4, store::ToString(p.kind))
      .Bind(5, p.pitch_deg)
      .Bind(6, p.yaw_deg)
      .Bind(7, p.measured_pitch_deg)
      .Bind(8, p.measured_yaw_deg)
      .Bind(9, p.alpha_deg)
      .Bind(10, p.beta_deg)
      .Bind(11, t.dynamic_pa)
      .Bind(12, t.static_abs_pa)
      .Bind(13, t.temperature_k)
      .Bind(14, t.relative_humidity)
      .Bind(15, t.density_kg_m3)
      .Bind(16, t.speed_m_s)
      .Bind(17, t.mach)
      .Bind(18, t.reynolds)
      .Bind(19, p.settle_s)
      .Bind(20, p.dwell_s)
      .Bind(21, p.started_ns)
      .Bind(22, p.finished_ns)
      .Bind(23, static_cast<std::int64_t>(p.flags))
      // The uint64 keeps its bit pattern in SQLite's int64.
      .Bind(24, static_cast<std::int64_t>(p.missing_frames));
}

// Columns 1.. of kSelectPoints (column 0 is the row id).
Result<SweepPoint> ReadPoint(const Statement& st, const store::Connection& db,
                             std::string_view operation) {
  SweepPoint p;
  p.index = st.Int(1);
  p.pass = st.Int(2);
  const std::string kind = st.Text(3);
  const auto parsed = store::ParsePointKind(kind);
  if (!parsed) {
    return std::unexpected(db.Failure(ErrorCode::kParse, std::string(operation) + ": point " +
                                                             std::to_string(p.index) +
                                                             ": unknown kind '" + kind + "'"));
  }
  p.kind = *parsed;
  p.pitch_deg = st.Double(4);
  p.yaw_deg = st.Double(5);
  p.measured_pitch_deg = st.Double(6);
  p.measured_yaw_deg = st.Double(7);
  p.alpha_deg = st.Double(8);
  p.beta_deg = st.Double(9);
  TunnelState& t = p.tunnel;
  t.dynamic_pa = st.Double(10);
  t.static_abs_pa = st.Double(11);
  t.temperature_k = st.Double(12);
  t.relative_humidity = st.Double(13);
  t.density_kg_m3 = st.Double(14);
  t.speed_m_s = st.Double(15);
  t.mach = st.Double(16);
  t.reynolds = st.Double(17);
  p.settle_s = st.Double(18);
  p.dwell_s = st.Double(19);
  p.started_ns = st.Int64(20);
  p.finished_ns = st.Int64(21);
  p.flags = static_cast<std::uint32_t>(st.Int64(22));
  p.missing_frames = static_cast<std::uint64_t>(st.Int64(23));
  return p;
}

}  // namespace

Status ProbeStore::CommitPoint(std::int64_t sweep_id, const SweepPoint& point,
                               const RawSamples* raw) {
  store::Connection& db = impl_->db;
  const std::string op =
      "commit point " + std::to_string(point.index) + " of sweep " + std::to_string(sweep_id);
  if (point.index < 0) {
    return std::unexpected(db.Failure(ErrorCode::kInvalidArgument, op + ": negative index"));
  }
  if (!store::ParsePointKind(store::ToString(point.kind))) {
    return std::unexpected(db.Failure(ErrorCode::kInvalidArgument, op + ": invalid point kind"));
  }
  auto tx = Transaction::Begin(db, Transaction::Mode::kWrite, op);
  if (!tx) return std::unexpected(tx.error());
  if (auto ok = store::RequireSweep(db, sweep_id, op); !ok) return ok;
  {
    auto st = db.Prepare("SELECT 1 FROM sweep_points WHERE sweep_id = ?1 AND point_index = ?2", op);
    if (!st) return std::unexpected(st.error());
    st->Bind(1, sweep_id).Bind(2, point.index);
    auto row = st->Step();
    if (!row) return std::unexpected(row.error());
    if (*row) {
      return std::unexpected(db.Failure(ErrorCode::kInvalidArgument,
                                        op + ": already committed (the stored point is kept)"));
    }
  }
  {
    auto st = db.Prepare(kInsertPoint, op);
    if (!st) return std::unexpected(st.error());
    BindPoint(*st, sweep_id, point);
    if (auto ok = st->Run(); !ok) return ok;
  }
  const std::int64_t point_id = sqlite3_last_insert_rowid(db.handle());
  if (auto ok = store::InsertChannels(db,
                                      "INSERT INTO point_channels (point_id, role, mean, std, "
                                      "sem, n, rejected) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)",
                                      point_id, point.channels, op);
      !ok) {
    return ok;
  }
  if (raw != nullptr) {
    const std::vector<std::uint8_t> blob = store::EncodeRawSamples(*raw);
    auto st =
        db.Prepare("INSERT INTO raw_samples (point_id, frames, data) VALUES (?1, ?2, ?3)", op);
    if (!st) return std::unexpected(st.error());
    st->Bind(1, point_id)
        .Bind(2, static_cast<std::int64_t>(store::LongestRole(*raw)))
        .BindBlob(3, blob);
    if (auto ok = st->Run(); !ok) return ok;
  }
  if (impl_->before_commit) impl_->before_commit();
  return tx->Commit();
}

void ProbeStore::SetBeforeCommitHook(std::function<void()> hook) {
  impl_->before_commit = std::move(hook);
}

Result<std::vector<SweepPoint>> ProbeStore::LoadPoints(std::int64_t sweep_id) {
  store::Connection& db = impl_->db;
  const std::string op = "load the points of sweep " + std::to_string(sweep_id);
  auto tx = Transaction::Begin(db, Transaction::Mode::kRead, op);
  if (!tx) return std::unexpected(tx.error());
  if (auto ok = store::RequireSweep(db, sweep_id, op); !ok) return std::unexpected(ok.error());
  std::vector<SweepPoint> points;
  std::unordered_map<std::int64_t, std::size_t> position;  // row id -> points[]
  {
    auto st = db.Prepare(kSelectPoints, op);
    if (!st) return std::unexpected(st.error());
    st->Bind(1, sweep_id);
    for (;;) {
      auto row = st->Step();
      if (!row) return std::unexpected(row.error());
      if (!*row) break;
      auto p = ReadPoint(*st, db, op);
      if (!p) return std::unexpected(p.error());
      position.emplace(st->Int64(0), points.size());
      points.push_back(std::move(*p));
    }
  }
  auto st = db.Prepare(
      "SELECT c.point_id, c.role, c.mean, c.std, c.sem, c.n, c.rejected FROM point_channels c "
      "JOIN sweep_points p ON p.id = c.point_id WHERE p.sweep_id = ?1",
      op);
  if (!st) return std::unexpected(st.error());
  st->Bind(1, sweep_id);
  for (;;) {
    auto row = st->Step();
    if (!row) return std::unexpected(row.error());
    if (!*row) break;
    const auto it = position.find(st->Int64(0));
    if (it == position.end()) continue;  // cannot happen within one snapshot
    if (auto ok = store::ReadChannelColumns(*st, 1, points[it->second].channels, db, op); !ok) {
      return std::unexpected(ok.error());
    }
  }
  if (auto ok = tx->Commit(); !ok) return std::unexpected(ok.error());
  return points;
}

Result<std::vector<int>> ProbeStore::CommittedIndices(std::int64_t sweep_id) {
  store::Connection& db = impl_->db;
  const std::string op = "list the committed points of sweep " + std::to_string(sweep_id);
  auto tx = Transaction::Begin(db, Transaction::Mode::kRead, op);
  if (!tx) return std::unexpected(tx.error());
  if (auto ok = store::RequireSweep(db, sweep_id, op); !ok) return std::unexpected(ok.error());
  auto st = db.Prepare(
      "SELECT point_index FROM sweep_points WHERE sweep_id = ?1 ORDER BY point_index", op);
  if (!st) return std::unexpected(st.error());
  st->Bind(1, sweep_id);
  std::vector<int> out;
  for (;;) {
    auto row = st->Step();
    if (!row) return std::unexpected(row.error());
    if (!*row) break;
    out.push_back(st->Int(0));
  }
  if (auto ok = tx->Commit(); !ok) return std::unexpected(ok.error());
  return out;
}

Result<RawSamples> ProbeStore::LoadRawSamples(std::int64_t sweep_id, int index) {
  store::Connection& db = impl_->db;
  const std::string op = "load the raw samples of point " + std::to_string(index) + " of sweep " +
                         std::to_string(sweep_id);
  auto tx = Transaction::Begin(db, Transaction::Mode::kRead, op);
  if (!tx) return std::unexpected(tx.error());
  if (auto ok = store::RequireSweep(db, sweep_id, op); !ok) return std::unexpected(ok.error());
  auto st = db.Prepare(
      "SELECT p.id, r.data FROM sweep_points p LEFT JOIN raw_samples r ON r.point_id = p.id "
      "WHERE p.sweep_id = ?1 AND p.point_index = ?2",
      op);
  if (!st) return std::unexpected(st.error());
  st->Bind(1, sweep_id).Bind(2, index);
  auto row = st->Step();
  if (!row) return std::unexpected(row.error());
  if (!*row) {
    return std::unexpected(db.Failure(ErrorCode::kInvalidArgument, op + ": no such point"));
  }
  if (st->IsNull(1)) {
    return std::unexpected(
        db.Failure(ErrorCode::kInvalidArgument, op + ": the point has no raw samples"));
  }
  auto raw = store::DecodeRawSamples(st->Blob(1));
  if (!raw) return std::unexpected(db.Failure(ErrorCode::kParse, op + ": " + raw.error().message));
  return raw;
}

}  // namespace probecal::calibration
