// ProbeStore: sweeps (create, read, list, find by imported file, status) and their zero
// readings. A sweep row is what a rig run or an import needs to be resumed or audited: the plan
// and conditions as JSON, where the data came from, and how far it got.
#include "store_impl.hpp"

namespace probecal::calibration {

using store::Statement;
using store::Transaction;

namespace {

constexpr const char* kSweepColumns =
    "id, probe_id, rig_config_id, plan_json, conditions_json, source, source_sha256, "
    "planned_points, status, status_message, created_utc, updated_utc";

Result<SweepRecord> ReadSweep(const Statement& st, const store::Connection& db) {
  SweepRecord s;
  s.id = st.Int64(0);
  s.probe_id = st.Int64(1);
  s.rig_config_id = st.OptionalInt64(2);
  s.plan_json = st.Text(3);
  s.conditions_json = st.Text(4);
  s.source = st.Text(5);
  s.source_sha256 = st.Text(6);
  s.planned_points = st.Int(7);
  const std::string status = st.Text(8);
  const auto parsed = store::ParseSweepStatus(status);
  if (!parsed) {
    return std::unexpected(db.Failure(
        ErrorCode::kParse, "sweep " + std::to_string(s.id) + ": unknown status '" + status + "'"));
  }
  s.status = *parsed;
  s.status_message = st.Text(9);
  s.created_utc = st.Text(10);
  s.updated_utc = st.Text(11);
  return s;
}

Result<std::vector<SweepRecord>> ReadSweeps(Statement& st, const store::Connection& db) {
  std::vector<SweepRecord> out;
  for (;;) {
    auto row = st.Step();
    if (!row) return std::unexpected(row.error());
    if (!*row) return out;
    auto s = ReadSweep(st, db);
    if (!s) return std::unexpected(s.error());
    out.push_back(std::move(*s));
  }
}

std::string_view ToString(ZeroReading::When when) {
  return when == ZeroReading::When::kAfter ? "after" : "before";
}

}  // namespace

Result<SweepRecord> ProbeStore::CreateSweep(SweepRecord sweep) {
  store::Connection& db = impl_->db;
  const std::string op = "create a sweep of probe id " + std::to_string(sweep.probe_id);
  if (sweep.planned_points < 0) {
    return std::unexpected(
        db.Failure(ErrorCode::kInvalidArgument, op + ": planned_points must be >= 0"));
  }
  if (ToString(sweep.status) == "unknown") {
    return std::unexpected(db.Failure(ErrorCode::kInvalidArgument, op + ": invalid status"));
  }
  auto tx = Transaction::Begin(db, Transaction::Mode::kWrite, op);
  if (!tx) return std::unexpected(tx.error());
  if (auto ok = store::RequireProbe(db, sweep.probe_id, op); !ok) {
    return std::unexpected(ok.error());
  }
  if (sweep.rig_config_id) {
    auto st = db.Prepare("SELECT 1 FROM rig_configs WHERE id = ?1", op);
    if (!st) return std::unexpected(st.error());
    st->Bind(1, *sweep.rig_config_id);
    auto row = st->Step();
    if (!row) return std::unexpected(row.error());
    if (!*row) {
      return std::unexpected(
          db.Failure(ErrorCode::kInvalidArgument,
                     op + ": no rig configuration " + std::to_string(*sweep.rig_config_id)));
    }
  }
  if (!sweep.source_sha256.empty()) {
    auto existing = FindSweepBySource(sweep.probe_id, sweep.source_sha256);
    if (!existing) return std::unexpected(existing.error());
    if (*existing) {
      return std::unexpected(db.Failure(ErrorCode::kInvalidArgument,
                                        op + ": the file with sha256 " + sweep.source_sha256 +
                                            " is already stored for this probe as sweep " +
                                            std::to_string((*existing)->id) + " (" +
                                            (*existing)->source + ")"));
    }
  }
  sweep.created_utc = store::NowUtc();
  sweep.updated_utc = sweep.created_utc;
  auto st = db.Prepare(
      "INSERT INTO sweeps (probe_id, rig_config_id, plan_json, conditions_json, source, "
      "source_sha256, planned_points, status, status_message, created_utc, updated_utc) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)",
      op);
  if (!st) return std::unexpected(st.error());
  st->Bind(1, sweep.probe_id)
      .Bind(2, sweep.rig_config_id)
      .Bind(3, sweep.plan_json)
      .Bind(4, sweep.conditions_json)
      .Bind(5, sweep.source);
  if (sweep.source_sha256.empty()) {
    st->BindNull(6);
  } else {
    st->Bind(6, sweep.source_sha256);
  }
  st->Bind(7, sweep.planned_points)
      .Bind(8, ToString(sweep.status))
      .Bind(9, sweep.status_message)
      .Bind(10, sweep.created_utc)
      .Bind(11, sweep.updated_utc);
  if (auto ok = st->Run(); !ok) return std::unexpected(ok.error());
  sweep.id = sqlite3_last_insert_rowid(db.handle());
  if (auto ok = tx->Commit(); !ok) return std::unexpected(ok.error());
  return sweep;
}

Result<SweepRecord> ProbeStore::GetSweep(std::int64_t sweep_id) {
  store::Connection& db = impl_->db;
  const std::string op = "read sweep " + std::to_string(sweep_id);
  static const std::string sql =
      std::string("SELECT ") + kSweepColumns + " FROM sweeps WHERE id = ?1";
  auto st = db.Prepare(sql.c_str(), op);
  if (!st) return std::unexpected(st.error());
  st->Bind(1, sweep_id);
  auto row = st->Step();
  if (!row) return std::unexpected(row.error());
  if (!*row) {
    return std::unexpected(
        db.Failure(ErrorCode::kInvalidArgument, "no sweep " + std::to_string(sweep_id)));
  }
  return ReadSweep(*st, db);
}

Result<std::vector<SweepRecord>> ProbeStore::ListSweeps(std::int64_t probe_id) {
  store::Connection& db = impl_->db;
  const std::string op = "list the sweeps of probe id " + std::to_string(probe_id);
  static const std::string sql =
      std::string("SELECT ") + kSweepColumns + " FROM sweeps WHERE probe_id = ?1 ORDER BY id";
  auto st = db.Prepare(sql.c_str(), op);
  if (!st) return std::unexpected(st.error());
  st->Bind(1, probe_id);
  return ReadSweeps(*st, db);
}

Result<std::optional<SweepRecord>> ProbeStore::FindSweepBySource(std::int64_t probe_id,
                                                                 std::string_view source_sha256) {
  store::Connection& db = impl_->db;
  const std::string op = "find the sweep of probe id " + std::to_string(probe_id) +
                         " from the file with sha256 " + std::string(source_sha256);
  static const std::string sql = std::string("SELECT ") + kSweepColumns +
                                 " FROM sweeps WHERE probe_id = ?1 AND source_sha256 = ?2";
  auto st = db.Prepare(sql.c_str(), op);
  if (!st) return std::unexpected(st.error());
  st->Bind(1, probe_id).Bind(2, source_sha256);
  auto all = ReadSweeps(*st, db);
  if (!all) return std::unexpected(all.error());
  if (all->empty()) return std::optional<SweepRecord>();
  return std::optional<SweepRecord>(std::move(all->front()));
}

Status ProbeStore::SetSweepStatus(std::int64_t sweep_id, SweepStatus status,
                                  std::string_view message) {
  store::Connection& db = impl_->db;
  const std::string op = "set the status of sweep " + std::to_string(sweep_id) + " to " +
                         std::string(ToString(status));
  if (ToString(status) == "unknown") {
    return std::unexpected(db.Failure(ErrorCode::kInvalidArgument, op + ": invalid status"));
  }
  auto st = db.Prepare(
      "UPDATE sweeps SET status = ?1, status_message = ?2, updated_utc = ?3 WHERE id = ?4", op);
  if (!st) return std::unexpected(st.error());
  st->Bind(1, ToString(status)).Bind(2, message).Bind(3, store::NowUtc()).Bind(4, sweep_id);
  if (auto ok = st->Run(); !ok) return ok;
  if (sqlite3_changes64(db.handle()) == 0) {
    return std::unexpected(
        db.Failure(ErrorCode::kInvalidArgument, op + ": no sweep " + std::to_string(sweep_id)));
  }
  return {};
}

// ---- Zero readings ---------------------------------------------------------------------------

Status ProbeStore::SaveZero(std::int64_t sweep_id, const ZeroReading& zero) {
  store::Connection& db = impl_->db;
  const std::string op = "save a zero reading of sweep " + std::to_string(sweep_id);
  if (zero.when != ZeroReading::When::kBefore && zero.when != ZeroReading::When::kAfter) {
    return std::unexpected(db.Failure(ErrorCode::kInvalidArgument, op + ": invalid 'when'"));
  }
  auto tx = Transaction::Begin(db, Transaction::Mode::kWrite, op);
  if (!tx) return std::unexpected(tx.error());
  if (auto ok = store::RequireSweep(db, sweep_id, op); !ok) return ok;
  {
    auto st = db.Prepare(
        "INSERT INTO zero_readings (sweep_id, taken_when, taken_ns, created_utc) "
        "VALUES (?1, ?2, ?3, ?4)",
        op);
    if (!st) return std::unexpected(st.error());
    st->Bind(1, sweep_id)
        .Bind(2, ToString(zero.when))
        .Bind(3, zero.taken_ns)
        .Bind(4, store::NowUtc());
    if (auto ok = st->Run(); !ok) return ok;
  }
  const std::int64_t zero_id = sqlite3_last_insert_rowid(db.handle());
  if (auto ok = store::InsertChannels(db,
                                      "INSERT INTO zero_channels (zero_id, role, mean, std, sem, "
                                      "n, rejected) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)",
                                      zero_id, zero.offsets, op);
      !ok) {
    return ok;
  }
  return tx->Commit();
}

Result<std::vector<ZeroReading>> ProbeStore::LoadZeros(std::int64_t sweep_id) {
  store::Connection& db = impl_->db;
  const std::string op = "load the zero readings of sweep " + std::to_string(sweep_id);
  auto tx = Transaction::Begin(db, Transaction::Mode::kRead, op);
  if (!tx) return std::unexpected(tx.error());
  if (auto ok = store::RequireSweep(db, sweep_id, op); !ok) return std::unexpected(ok.error());
  // One row per (zero, role), zeros without channel rows included (LEFT JOIN).
  auto st = db.Prepare(
      "SELECT z.id, z.taken_when, z.taken_ns, c.role, c.mean, c.std, c.sem, c.n, c.rejected "
      "FROM zero_readings z LEFT JOIN zero_channels c ON c.zero_id = z.id "
      "WHERE z.sweep_id = ?1 ORDER BY z.taken_ns, z.id",
      op);
  if (!st) return std::unexpected(st.error());
  st->Bind(1, sweep_id);
  std::vector<ZeroReading> out;
  std::int64_t current = -1;
  for (;;) {
    auto row = st->Step();
    if (!row) return std::unexpected(row.error());
    if (!*row) break;
    if (st->Int64(0) != current) {
      current = st->Int64(0);
      ZeroReading z;
      z.when = st->Text(1) == "after" ? ZeroReading::When::kAfter : ZeroReading::When::kBefore;
      z.taken_ns = st->Int64(2);
      out.push_back(z);
    }
    if (st->IsNull(3)) continue;
    if (auto ok = store::ReadChannelColumns(*st, 3, out.back().offsets, db, op); !ok) {
      return std::unexpected(ok.error());
    }
  }
  if (auto ok = tx->Commit(); !ok) return std::unexpected(ok.error());
  return out;
}

}  // namespace probecal::calibration
