// Opening a probe library (schema.hpp): recognise the file before writing anything to it, set
// the connection up, and bring the schema to the current version one migration (one
// transaction) at a time. A foreign SQLite file, a text file or a database from a newer probecal
// is refused untouched: the WAL switch, which rewrites the header, comes only after the checks.
//
// Adding a migration: write resources/sql/NNN_what.sql with the next number (the per-aircraft
// bias-correction table is planned as 002). Plain CREATE/ALTER statements only; the file runs
// inside the migration's transaction with foreign keys on, and PRAGMA foreign_key_check must be
// clean before it commits.
#include <cstdio>
#include <string>

#include "schema.hpp"

namespace probecal::calibration::store {
namespace {

// The application_id pragma with the constant spelled out (pragmas take no bound parameters).
constexpr const char* kSetApplicationId = "PRAGMA application_id = 1346584908";
static_assert(kApplicationId == 1346584908);

Result<std::int64_t> PragmaInteger(Connection& db, const char* sql, std::string_view operation) {
  auto st = db.Prepare(sql, operation);
  if (!st) return std::unexpected(st.error());
  auto row = st->Step();
  if (!row) return std::unexpected(row.error());
  if (!*row)
    return std::unexpected(db.Failure(ErrorCode::kIo, std::string(operation) + ": no value"));
  return st->Int64(0);
}

std::string Hex32(std::int64_t v) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "0x%08x", static_cast<unsigned>(v & 0xffffffff));
  return buffer;
}

// Refuses files that are not (empty or) probecal databases, and newer schemas.
Status CheckIdentity(Connection& db) {
  auto app = PragmaInteger(db, "PRAGMA application_id", "read the database header");
  if (!app) {
    if (app.error().code == ErrorCode::kParse) {
      return std::unexpected(db.Failure(
          ErrorCode::kParse,
          "not an SQLite database, so not a probecal database (" + app.error().message + ")"));
    }
    return std::unexpected(app.error());
  }
  auto version = PragmaInteger(db, "PRAGMA user_version", "read the schema version");
  if (!version) return std::unexpected(version.error());
  auto objects =
      PragmaInteger(db, "SELECT count(*) FROM sqlite_schema", "read the database schema");
  if (!objects) return std::unexpected(objects.error());

  const bool empty = *app == 0 && *version == 0 && *objects == 0;
  if (!empty && *app != kApplicationId) {
    return std::unexpected(db.Failure(ErrorCode::kInvalidArgument,
                                      "not a probecal database (application_id " + Hex32(*app) +
                                          ", expected " + Hex32(kApplicationId) + "; " +
                                          std::to_string(*objects) + " schema objects)"));
  }
  if (*version > CurrentSchemaVersion()) {
    return std::unexpected(db.Failure(
        ErrorCode::kUnsupported,
        "schema version " + std::to_string(*version) + " is newer than this probecal supports (" +
            std::to_string(CurrentSchemaVersion()) + "); open it with a newer probecal"));
  }
  if (*version < 0) {
    return std::unexpected(
        db.Failure(ErrorCode::kParse, "invalid schema version " + std::to_string(*version)));
  }
  return {};
}

// WAL: readers never block the writer and a committed transaction survives a crash of the
// process (the WAL is in the file system). synchronous=NORMAL syncs the WAL at checkpoints, not
// at every commit: a process crash (SIGKILL) loses nothing that was committed; only a power loss
// or OS crash can lose the last transactions, and it never corrupts the database.
Status ConfigureConnection(Connection& db) {
  {
    auto st = db.Prepare("PRAGMA journal_mode = WAL", "switch to the WAL journal");
    if (!st) return std::unexpected(st.error());
    auto row = st->Step();
    if (!row) return std::unexpected(row.error());
    const std::string mode = *row ? st->Text(0) : std::string();
    if (mode != "wal") {
      return std::unexpected(db.Failure(
          ErrorCode::kIo, "cannot use the WAL journal (journal_mode is '" + mode + "')"));
    }
  }
  if (auto ok = db.Exec("PRAGMA foreign_keys = ON; PRAGMA synchronous = NORMAL",
                        "set the connection pragmas");
      !ok) {
    return ok;
  }
  auto fk = PragmaInteger(db, "PRAGMA foreign_keys", "check foreign keys");
  if (!fk) return std::unexpected(fk.error());
  if (*fk != 1) {
    return std::unexpected(
        db.Failure(ErrorCode::kUnsupported, "this SQLite build cannot enforce foreign keys"));
  }
  return {};
}

Status Apply(Connection& db, const Migration& m) {
  const std::string operation =
      std::string("migrate to schema version ") + std::to_string(m.version) + " (" + m.file + ")";
  auto tx = Transaction::Begin(db, Transaction::Mode::kWrite, operation);
  if (!tx) return std::unexpected(tx.error());
  // Another process may have migrated while this one waited for the write lock.
  auto now = PragmaInteger(db, "PRAGMA user_version", operation);
  if (!now) return std::unexpected(now.error());
  if (*now >= m.version) return tx->Commit();
  if (*now != m.version - 1) {
    return std::unexpected(db.Failure(ErrorCode::kIo, operation +
                                                          ": the database changed to "
                                                          "schema version " +
                                                          std::to_string(*now)));
  }
  if (auto ok = db.Exec(m.sql, operation); !ok) return ok;
  if (auto ok = db.Exec(m.set_version, operation); !ok) return ok;
  if (auto ok = db.Exec(kSetApplicationId, operation); !ok) return ok;
  {
    auto st = db.Prepare("PRAGMA foreign_key_check", operation);
    if (!st) return std::unexpected(st.error());
    auto row = st->Step();
    if (!row) return std::unexpected(row.error());
    if (*row) {
      return std::unexpected(db.Failure(
          ErrorCode::kIo, operation + ": foreign key violation in table " + st->Text(0)));
    }
  }
  return tx->Commit();
}

}  // namespace

Result<int> PrepareDatabase(Connection& db) {
  sqlite3_busy_timeout(db.handle(), kBusyTimeoutMs);
  if (auto ok = CheckIdentity(db); !ok) return std::unexpected(ok.error());
  if (auto ok = ConfigureConnection(db); !ok) return std::unexpected(ok.error());
  for (const Migration& m : Migrations()) {
    // Only a database that needs the migration takes the write lock.
    auto version = PragmaInteger(db, "PRAGMA user_version", "read the schema version");
    if (!version) return std::unexpected(version.error());
    if (*version >= m.version) continue;
    if (auto ok = Apply(db, m); !ok) return std::unexpected(ok.error());
  }
  auto version = PragmaInteger(db, "PRAGMA user_version", "read the schema version");
  if (!version) return std::unexpected(version.error());
  return static_cast<int>(*version);
}

}  // namespace probecal::calibration::store
