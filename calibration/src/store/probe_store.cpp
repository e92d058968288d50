// ProbeStore: opening (default path, folder creation, schema checks and migrations), integrity
// check, connection settings, caller-scoped transactions, probes and rig configurations.
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <system_error>

#include <pwd.h>
#include <unistd.h>

#include "schema.hpp"
#include "sha256.hpp"
#include "store_impl.hpp"

namespace probecal::calibration {

using store::Statement;
using store::Transaction;

namespace {

ProbeRecord ReadProbe(const Statement& st) {
  ProbeRecord p;
  p.id = st.Int64(0);
  p.name = st.Text(1);
  p.serial = st.Text(2);
  p.holes = st.Int(3);
  p.geometry = st.Text(4);
  p.notes = st.Text(5);
  p.created_utc = st.Text(6);
  return p;
}

}  // namespace

// ---- Opening ---------------------------------------------------------------------------------

std::filesystem::path ProbeStore::DefaultPath() {
  const std::filesystem::path tail = std::filesystem::path("probecal") / "probecal.db";
  if (const char* xdg = std::getenv("XDG_DATA_HOME"); xdg != nullptr && xdg[0] == '/') {
    return std::filesystem::path(xdg) / tail;
  }
  std::filesystem::path home;
  if (const char* h = std::getenv("HOME"); h != nullptr && h[0] != '\0') {
    home = h;
  } else if (const passwd* pw = ::getpwuid(::getuid()); pw != nullptr && pw->pw_dir != nullptr) {
    home = pw->pw_dir;
  }
  return home / ".local" / "share" / tail;
}

Result<ProbeStore> ProbeStore::Open(const std::filesystem::path& path, Access access) {
  if (path.empty()) return MakeError(ErrorCode::kInvalidArgument, "empty probe library path");
  std::error_code exists_ec;
  if (access == Access::kExisting && !std::filesystem::exists(path, exists_ec)) {
    return std::unexpected(Error{ErrorCode::kInvalidArgument,
                                 "no such probe library (probe add, import or sweep create one)",
                                 path.string(), 0, -1});
  }
  if (access == Access::kCreate && path.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(path.parent_path(), ec);
    if (ec) {
      return std::unexpected(Error{
          ErrorCode::kIo, "create the folder " + path.parent_path().string() + ": " + ec.message(),
          path.string(), 0, -1});
    }
  }
  auto connection = store::Connection::Open(path);
  if (!connection) return std::unexpected(connection.error());
  auto impl = std::make_unique<Impl>(std::move(*connection));
  auto version = store::PrepareDatabase(impl->db);
  if (!version) return std::unexpected(version.error());
  impl->schema_version = *version;
  return ProbeStore(std::move(impl));
}

ProbeStore::ProbeStore(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ProbeStore::ProbeStore(ProbeStore&&) noexcept = default;
ProbeStore& ProbeStore::operator=(ProbeStore&&) noexcept = default;
ProbeStore::~ProbeStore() = default;

const std::filesystem::path& ProbeStore::path() const { return impl_->db.path(); }
int ProbeStore::schema_version() const { return impl_->schema_version; }

Result<std::string> ProbeStore::IntegrityCheck() {
  store::Connection& db = impl_->db;
  auto tx = Transaction::Begin(db, Transaction::Mode::kRead, "integrity check");
  if (!tx) return std::unexpected(tx.error());
  std::string report;
  {
    auto st = db.Prepare("PRAGMA integrity_check", "integrity check");
    if (!st) return std::unexpected(st.error());
    for (;;) {
      auto row = st->Step();
      if (!row) return std::unexpected(row.error());
      if (!*row) break;
      if (!report.empty()) report += '\n';
      report += st->Text(0);
    }
  }
  auto st = db.Prepare("PRAGMA foreign_key_check", "foreign key check");
  if (!st) return std::unexpected(st.error());
  for (;;) {
    auto row = st->Step();
    if (!row) return std::unexpected(row.error());
    if (!*row) break;
    if (report == "ok") report.clear();
    if (!report.empty()) report += '\n';
    report += "foreign key violation: " + st->Text(0) + " row " + std::to_string(st->Int64(1)) +
              " refers to a missing " + st->Text(2);
  }
  if (auto ok = tx->Commit(); !ok) return std::unexpected(ok.error());
  return report;
}

Result<StoreSettings> ProbeStore::Settings() {
  store::Connection& db = impl_->db;
  constexpr const char* kPragmas[] = {"PRAGMA journal_mode", "PRAGMA foreign_keys",
                                      "PRAGMA synchronous",  "PRAGMA busy_timeout",
                                      "PRAGMA user_version", "PRAGMA application_id"};
  StoreSettings out;
  for (int k = 0; k < 6; ++k) {
    auto st = db.Prepare(kPragmas[k], "read the connection settings");
    if (!st) return std::unexpected(st.error());
    auto row = st->Step();
    if (!row) return std::unexpected(row.error());
    if (!*row) continue;
    switch (k) {
      case 0:
        out.journal_mode = st->Text(0);
        break;
      case 1:
        out.foreign_keys = st->Int(0) != 0;
        break;
      case 2:
        out.synchronous = st->Int(0);
        break;
      case 3:
        out.busy_timeout_ms = st->Int(0);
        break;
      case 4:
        out.user_version = st->Int(0);
        break;
      default:
        out.application_id = static_cast<std::int32_t>(st->Int64(0));
        break;
    }
  }
  return out;
}

Status ProbeStore::RunInTransaction(const std::function<Status()>& work) {
  auto tx = Transaction::Begin(impl_->db, Transaction::Mode::kWrite, "transaction");
  if (!tx) return std::unexpected(tx.error());
  if (auto ok = work(); !ok) return ok;  // rolled back by ~Transaction
  return tx->Commit();
}

// ---- Probes ----------------------------------------------------------------------------------

Result<ProbeRecord> ProbeStore::AddProbe(ProbeRecord probe) {
  store::Connection& db = impl_->db;
  const std::string op = "add probe '" + probe.name + "'";
  if (probe.name.empty()) {
    return std::unexpected(db.Failure(ErrorCode::kInvalidArgument, op + ": empty name"));
  }
  if (probe.holes <= 0) {
    return std::unexpected(db.Failure(ErrorCode::kInvalidArgument, op + ": holes must be > 0"));
  }
  if (probe.created_utc.empty()) probe.created_utc = store::NowUtc();
  auto tx = Transaction::Begin(db, Transaction::Mode::kWrite, op);
  if (!tx) return std::unexpected(tx.error());
  {
    auto st = db.Prepare("SELECT 1 FROM probes WHERE name = ?1", op);
    if (!st) return std::unexpected(st.error());
    st->Bind(1, probe.name);
    auto row = st->Step();
    if (!row) return std::unexpected(row.error());
    if (*row) {
      return std::unexpected(db.Failure(ErrorCode::kInvalidArgument, op + ": already exists"));
    }
  }
  auto st = db.Prepare(
      "INSERT INTO probes (name, serial, holes, geometry, notes, created_utc) "
      "VALUES (?1, ?2, ?3, ?4, ?5, ?6)",
      op);
  if (!st) return std::unexpected(st.error());
  st->Bind(1, probe.name)
      .Bind(2, probe.serial)
      .Bind(3, probe.holes)
      .Bind(4, probe.geometry)
      .Bind(5, probe.notes)
      .Bind(6, probe.created_utc);
  if (auto ok = st->Run(); !ok) return std::unexpected(ok.error());
  probe.id = sqlite3_last_insert_rowid(db.handle());
  if (auto ok = tx->Commit(); !ok) return std::unexpected(ok.error());
  return probe;
}

Result<ProbeRecord> ProbeStore::FindProbe(std::string_view name) {
  store::Connection& db = impl_->db;
  const std::string op = "find probe '" + std::string(name) + "'";
  auto st = db.Prepare(
      "SELECT id, name, serial, holes, geometry, notes, created_utc "
      "FROM probes WHERE name = ?1",
      op);
  if (!st) return std::unexpected(st.error());
  st->Bind(1, name);
  auto row = st->Step();
  if (!row) return std::unexpected(row.error());
  if (!*row) {
    return std::unexpected(
        db.Failure(ErrorCode::kInvalidArgument, "no probe '" + std::string(name) + "'"));
  }
  return ReadProbe(*st);
}

Result<ProbeRecord> ProbeStore::GetProbe(std::int64_t probe_id) {
  store::Connection& db = impl_->db;
  const std::string op = "get probe id " + std::to_string(probe_id);
  auto st = db.Prepare(
      "SELECT id, name, serial, holes, geometry, notes, created_utc "
      "FROM probes WHERE id = ?1",
      op);
  if (!st) return std::unexpected(st.error());
  st->Bind(1, probe_id);
  auto row = st->Step();
  if (!row) return std::unexpected(row.error());
  if (!*row) {
    return std::unexpected(
        db.Failure(ErrorCode::kInvalidArgument, "no probe id " + std::to_string(probe_id)));
  }
  return ReadProbe(*st);
}

Result<std::vector<ProbeRecord>> ProbeStore::ListProbes() {
  store::Connection& db = impl_->db;
  auto st = db.Prepare(
      "SELECT id, name, serial, holes, geometry, notes, created_utc "
      "FROM probes ORDER BY name",
      "list probes");
  if (!st) return std::unexpected(st.error());
  std::vector<ProbeRecord> out;
  for (;;) {
    auto row = st->Step();
    if (!row) return std::unexpected(row.error());
    if (!*row) break;
    out.push_back(ReadProbe(*st));
  }
  return out;
}

// ---- Rig configurations ----------------------------------------------------------------------

Result<std::int64_t> ProbeStore::AddRigConfig(std::string_view name, std::string_view config_json) {
  store::Connection& db = impl_->db;
  const std::string op = "add rig configuration '" + std::string(name) + "'";
  std::string canonical;
  try {
    canonical = nlohmann::json::parse(config_json).dump();
  } catch (const std::exception& e) {
    return std::unexpected(
        db.Failure(ErrorCode::kParse, op + ": not valid JSON: " + std::string(e.what())));
  }
  const std::string sha = store::Sha256Hex(canonical);
  auto tx = Transaction::Begin(db, Transaction::Mode::kWrite, op);
  if (!tx) return std::unexpected(tx.error());
  {
    auto st = db.Prepare(
        "INSERT INTO rig_configs (name, sha256, config_json, created_utc) "
        "VALUES (?1, ?2, ?3, ?4) ON CONFLICT (sha256) DO NOTHING",
        op);
    if (!st) return std::unexpected(st.error());
    st->Bind(1, name).Bind(2, sha).Bind(3, config_json).Bind(4, store::NowUtc());
    if (auto ok = st->Run(); !ok) return std::unexpected(ok.error());
  }
  auto st = db.Prepare("SELECT id FROM rig_configs WHERE sha256 = ?1", op);
  if (!st) return std::unexpected(st.error());
  st->Bind(1, sha);
  auto row = st->Step();
  if (!row) return std::unexpected(row.error());
  if (!*row) return std::unexpected(db.Failure(ErrorCode::kIo, op + ": row vanished"));
  const std::int64_t id = st->Int64(0);
  if (auto ok = tx->Commit(); !ok) return std::unexpected(ok.error());
  return id;
}

Result<std::string> ProbeStore::RigConfigJson(std::int64_t rig_config_id) {
  store::Connection& db = impl_->db;
  const std::string op = "read rig configuration " + std::to_string(rig_config_id);
  auto st = db.Prepare("SELECT config_json FROM rig_configs WHERE id = ?1", op);
  if (!st) return std::unexpected(st.error());
  st->Bind(1, rig_config_id);
  auto row = st->Step();
  if (!row) return std::unexpected(row.error());
  if (!*row) {
    return std::unexpected(db.Failure(ErrorCode::kInvalidArgument,
                                      "no rig configuration " + std::to_string(rig_config_id)));
  }
  return st->Text(0);
}

}  // namespace probecal::calibration
