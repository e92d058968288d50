// Private to the probe store: a thin C++ layer over one sqlite3 connection. Prepared statements
// are cached per SQL text and only ever take values through bound parameters; every SQLite
// failure becomes an Error that names the database file (Error::file) and the operation. NaN
// doubles are bound as NULL and NULL reads back as NaN, since SQLite cannot store NaN.
// Transactions nest: the outermost is BEGIN IMMEDIATE (so a second writer waits in the busy
// handler at BEGIN instead of failing on a lock upgrade), inner ones are savepoints.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "probecal/core/error.hpp"

namespace probecal::calibration::store {

// Current UTC time as ISO 8601 with milliseconds, e.g. "2026-12-12T14:00:00.123Z".
std::string NowUtc();

class Connection;

// One use of a prepared statement: bind, step, read columns. Resets the statement and clears
// its bindings when destroyed, so the cached statement is ready for the next use.
class Statement {
 public:
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&&) = delete;
  Statement(const Statement&) = delete;
  ~Statement();

  // Parameters are 1-based, as in SQLite. A binding failure is reported by the next Step().
  Statement& Bind(int index, double value);  // NaN is bound as NULL
  Statement& Bind(int index, std::int64_t value);
  Statement& Bind(int index, int value) { return Bind(index, static_cast<std::int64_t>(value)); }
  Statement& Bind(int index, std::string_view text);
  Statement& Bind(int index, const std::optional<std::int64_t>& value);  // empty is NULL
  Statement& BindBlob(int index, std::span<const std::uint8_t> bytes);
  Statement& BindNull(int index);

  // True when a row is available, false when the statement is done.
  Result<bool> Step();
  // Steps to the end (for statements that return no rows).
  Status Run();

  [[nodiscard]] bool IsNull(int column) const;
  [[nodiscard]] double Double(int column) const;  // NULL is NaN
  [[nodiscard]] std::int64_t Int64(int column) const;
  [[nodiscard]] int Int(int column) const;
  [[nodiscard]] std::string Text(int column) const;
  [[nodiscard]] std::optional<std::int64_t> OptionalInt64(int column) const;
  [[nodiscard]] std::vector<std::uint8_t> Blob(int column) const;

 private:
  friend class Connection;
  Statement(Connection* connection, sqlite3_stmt* stmt, bool owned, std::string_view operation);
  void NoteBind(int rc);

  Connection* connection_ = nullptr;
  sqlite3_stmt* stmt_ = nullptr;
  bool owned_ = false;  // not from the cache: finalized on destruction
  int bind_rc_ = SQLITE_OK;
  std::string operation_;
};

class Connection {
 public:
  // Opens (creating) the file; no pragmas, no schema checks (migrations.cpp does those).
  static Result<Connection> Open(const std::filesystem::path& path);

  Connection(Connection&& other) noexcept;
  Connection& operator=(Connection&& other) noexcept;
  Connection(const Connection&) = delete;
  ~Connection();

  [[nodiscard]] sqlite3* handle() const { return db_; }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

  // A prepared statement for `sql` (one statement), from the cache when it is not in use.
  Result<Statement> Prepare(const char* sql, std::string_view operation);
  // Runs a script of constant SQL without parameters (schema, transaction control, pragmas).
  Status Exec(const char* sql, std::string_view operation);

  // The error SQLite reports for the last call on this connection, which returned `rc`.
  [[nodiscard]] Error SqliteError(int rc, std::string_view operation) const;
  // An error about this database that is not a SQLite failure.
  [[nodiscard]] Error Failure(ErrorCode code, std::string message) const;

  // Transaction nesting, maintained by Transaction.
  int depth = 0;

 private:
  friend class Statement;
  Connection(sqlite3* db, std::filesystem::path path);
  void Release(sqlite3_stmt* stmt);
  void Close();

  sqlite3* db_ = nullptr;
  std::filesystem::path path_;
  struct Cached {
    sqlite3_stmt* stmt = nullptr;
    bool in_use = false;
  };
  std::unordered_map<std::string, Cached> cache_;
};

// A transaction, or a savepoint inside one. Rolled back on destruction unless committed.
class Transaction {
 public:
  enum class Mode {
    kRead,   // one consistent snapshot for several SELECTs (nothing to do when nested)
    kWrite,  // BEGIN IMMEDIATE, or a savepoint when nested
  };
  static Result<Transaction> Begin(Connection& db, Mode mode, std::string_view operation);

  Transaction(Transaction&& other) noexcept;
  Transaction& operator=(Transaction&&) = delete;
  Transaction(const Transaction&) = delete;
  ~Transaction();

  Status Commit();

 private:
  enum class Kind { kNone, kTop, kSavepoint };
  Transaction(Connection* db, Kind kind, std::string_view operation);
  void Rollback();

  Connection* db_ = nullptr;
  Kind kind_ = Kind::kNone;
  bool done_ = false;
  std::string operation_;
};

}  // namespace probecal::calibration::store
