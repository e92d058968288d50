// The sqlite3 wrapper of the probe store (db.hpp): connection, cached prepared statements with
// bound parameters, nested transactions, and the mapping of SQLite result codes to Errors that
// name the database file and what was being done.
#include "db.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <utility>

namespace probecal::calibration::store {
namespace {

ErrorCode CodeFor(int rc) {
  switch (rc & 0xff) {
    case SQLITE_CONSTRAINT:
    case SQLITE_MISMATCH:
    case SQLITE_RANGE:
    case SQLITE_TOOBIG:
      return ErrorCode::kInvalidArgument;
    case SQLITE_NOTADB:
    case SQLITE_CORRUPT:
    case SQLITE_FORMAT:
      return ErrorCode::kParse;
    default:
      return ErrorCode::kIo;  // busy, locked, I/O, full, read-only, cannot open, ...
  }
}

}  // namespace

std::string NowUtc() {
  const auto now = std::chrono::system_clock::now();
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count();
  const std::time_t seconds = static_cast<std::time_t>(ms / 1000);
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  char buffer[40];
  const std::size_t n = std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%S", &tm);
  std::snprintf(buffer + n, sizeof buffer - n, ".%03dZ", static_cast<int>(ms % 1000));
  return buffer;
}

// ---- Statement -------------------------------------------------------------------------------

Statement::Statement(Connection* connection, sqlite3_stmt* stmt, bool owned,
                     std::string_view operation)
    : connection_(connection), stmt_(stmt), owned_(owned), operation_(operation) {}

Statement::Statement(Statement&& other) noexcept
    : connection_(std::exchange(other.connection_, nullptr)),
      stmt_(std::exchange(other.stmt_, nullptr)),
      owned_(other.owned_),
      bind_rc_(other.bind_rc_),
      operation_(std::move(other.operation_)) {}

Statement::~Statement() {
  if (stmt_ == nullptr) return;
  if (owned_) {
    sqlite3_finalize(stmt_);
  } else {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
    connection_->Release(stmt_);
  }
}

void Statement::NoteBind(int rc) {
  if (rc != SQLITE_OK && bind_rc_ == SQLITE_OK) bind_rc_ = rc;
}

Statement& Statement::Bind(int index, double value) {
  NoteBind(std::isnan(value) ? sqlite3_bind_null(stmt_, index)
                             : sqlite3_bind_double(stmt_, index, value));
  return *this;
}

Statement& Statement::Bind(int index, std::int64_t value) {
  NoteBind(sqlite3_bind_int64(stmt_, index, static_cast<sqlite3_int64>(value)));
  return *this;
}

Statement& Statement::Bind(int index, std::string_view text) {
  // SQLITE_TRANSIENT: SQLite copies, so the caller's buffer may go away before Step(). An empty
  // view may have a null data(), which SQLite would bind as NULL instead of ''.
  NoteBind(sqlite3_bind_text64(stmt_, index, text.data() != nullptr ? text.data() : "", text.size(),
                               SQLITE_TRANSIENT, SQLITE_UTF8));
  return *this;
}

Statement& Statement::Bind(int index, const std::optional<std::int64_t>& value) {
  return value ? Bind(index, *value) : BindNull(index);
}

Statement& Statement::BindBlob(int index, std::span<const std::uint8_t> bytes) {
  // A zero-length blob must not be bound with a null pointer (that would be NULL).
  static const std::uint8_t kEmpty = 0;
  NoteBind(sqlite3_bind_blob64(stmt_, index, bytes.empty() ? &kEmpty : bytes.data(), bytes.size(),
                               SQLITE_TRANSIENT));
  return *this;
}

Statement& Statement::BindNull(int index) {
  NoteBind(sqlite3_bind_null(stmt_, index));
  return *this;
}

Result<bool> Statement::Step() {
  if (bind_rc_ != SQLITE_OK) {
    return std::unexpected(connection_->Failure(
        CodeFor(bind_rc_), operation_ + ": cannot bind a parameter: " + sqlite3_errstr(bind_rc_)));
  }
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  return std::unexpected(connection_->SqliteError(rc, operation_));
}

Status Statement::Run() {
  for (;;) {
    auto row = Step();
    if (!row) return std::unexpected(row.error());
    if (!*row) return {};
  }
}

bool Statement::IsNull(int column) const {
  return sqlite3_column_type(stmt_, column) == SQLITE_NULL;
}

double Statement::Double(int column) const {
  if (IsNull(column)) return std::numeric_limits<double>::quiet_NaN();
  return sqlite3_column_double(stmt_, column);
}

std::int64_t Statement::Int64(int column) const {
  return static_cast<std::int64_t>(sqlite3_column_int64(stmt_, column));
}

int Statement::Int(int column) const { return sqlite3_column_int(stmt_, column); }

std::string Statement::Text(int column) const {
  const unsigned char* text = sqlite3_column_text(stmt_, column);
  const int bytes = sqlite3_column_bytes(stmt_, column);
  if (text == nullptr || bytes <= 0) return {};
  return std::string(reinterpret_cast<const char*>(text), static_cast<std::size_t>(bytes));
}

std::optional<std::int64_t> Statement::OptionalInt64(int column) const {
  if (IsNull(column)) return std::nullopt;
  return Int64(column);
}

std::vector<std::uint8_t> Statement::Blob(int column) const {
  const void* data = sqlite3_column_blob(stmt_, column);
  const int bytes = sqlite3_column_bytes(stmt_, column);
  if (data == nullptr || bytes <= 0) return {};
  const auto* p = static_cast<const std::uint8_t*>(data);
  return std::vector<std::uint8_t>(p, p + bytes);
}

// ---- Connection ------------------------------------------------------------------------------

Connection::Connection(sqlite3* db, std::filesystem::path path) : db_(db), path_(std::move(path)) {}

Connection::Connection(Connection&& other) noexcept
    : depth(std::exchange(other.depth, 0)),
      db_(std::exchange(other.db_, nullptr)),
      path_(std::move(other.path_)),
      cache_(std::move(other.cache_)) {
  other.cache_.clear();
}

Connection& Connection::operator=(Connection&& other) noexcept {
  if (this != &other) {
    Close();
    depth = std::exchange(other.depth, 0);
    db_ = std::exchange(other.db_, nullptr);
    path_ = std::move(other.path_);
    cache_ = std::move(other.cache_);
    other.cache_.clear();
  }
  return *this;
}

Connection::~Connection() { Close(); }

void Connection::Close() {
  for (auto& [sql, cached] : cache_) sqlite3_finalize(cached.stmt);
  cache_.clear();
  if (db_ != nullptr) sqlite3_close_v2(db_);
  db_ = nullptr;
}

Result<Connection> Connection::Open(const std::filesystem::path& path) {
  sqlite3* db = nullptr;
  // NOMUTEX: one connection per ProbeStore, used by one thread at a time.
  const int flags =
      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX | SQLITE_OPEN_EXRESCODE;
  const int rc = sqlite3_open_v2(path.c_str(), &db, flags, nullptr);
  if (rc != SQLITE_OK) {
    std::string what = db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
    sqlite3_close_v2(db);
    return std::unexpected(
        Error{CodeFor(rc), "open the probe library: " + what, path.string(), 0, -1});
  }
  sqlite3_extended_result_codes(db, 1);
  return Connection(db, path);
}

Error Connection::SqliteError(int rc, std::string_view operation) const {
  std::string what = db_ != nullptr ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
  return Error{CodeFor(rc), std::string(operation) + ": " + what, path_.string(), 0, -1};
}

Error Connection::Failure(ErrorCode code, std::string message) const {
  return Error{code, std::move(message), path_.string(), 0, -1};
}

Result<Statement> Connection::Prepare(const char* sql, std::string_view operation) {
  auto it = cache_.find(sql);
  if (it != cache_.end() && !it->second.in_use) {
    it->second.in_use = true;
    return Statement(this, it->second.stmt, false, operation);
  }
  sqlite3_stmt* stmt = nullptr;
  const bool cache = it == cache_.end();
  const int rc =
      sqlite3_prepare_v3(db_, sql, -1, cache ? SQLITE_PREPARE_PERSISTENT : 0, &stmt, nullptr);
  if (rc != SQLITE_OK) return std::unexpected(SqliteError(rc, operation));
  if (!cache) return Statement(this, stmt, true, operation);  // the cached one is busy
  cache_.emplace(sql, Cached{stmt, true});
  return Statement(this, stmt, false, operation);
}

void Connection::Release(sqlite3_stmt* stmt) {
  for (auto& [sql, cached] : cache_) {
    if (cached.stmt == stmt) {
      cached.in_use = false;
      return;
    }
  }
}

Status Connection::Exec(const char* sql, std::string_view operation) {
  const int rc = sqlite3_exec(db_, sql, nullptr, nullptr, nullptr);
  if (rc != SQLITE_OK) return std::unexpected(SqliteError(rc, operation));
  return {};
}

// ---- Transaction -----------------------------------------------------------------------------

Transaction::Transaction(Connection* db, Kind kind, std::string_view operation)
    : db_(db), kind_(kind), operation_(operation) {}

Transaction::Transaction(Transaction&& other) noexcept
    : db_(std::exchange(other.db_, nullptr)),
      kind_(other.kind_),
      done_(std::exchange(other.done_, true)),
      operation_(std::move(other.operation_)) {}

Result<Transaction> Transaction::Begin(Connection& db, Mode mode, std::string_view operation) {
  if (db.depth > 0) {
    if (mode == Mode::kRead) return Transaction(&db, Kind::kNone, operation);
    if (auto ok = db.Exec("SAVEPOINT probecal_nested", operation); !ok) {
      return std::unexpected(ok.error());
    }
    ++db.depth;
    return Transaction(&db, Kind::kSavepoint, operation);
  }
  const char* begin = mode == Mode::kWrite ? "BEGIN IMMEDIATE" : "BEGIN DEFERRED";
  if (auto ok = db.Exec(begin, operation); !ok) return std::unexpected(ok.error());
  ++db.depth;
  return Transaction(&db, Kind::kTop, operation);
}

Status Transaction::Commit() {
  if (db_ == nullptr || done_) return {};
  if (kind_ == Kind::kNone) {
    done_ = true;
    return {};
  }
  const char* sql = kind_ == Kind::kTop ? "COMMIT" : "RELEASE probecal_nested";
  if (auto ok = db_->Exec(sql, operation_); !ok) return ok;  // still open: rolled back later
  done_ = true;
  --db_->depth;
  return {};
}

void Transaction::Rollback() {
  if (db_ == nullptr || done_) return;
  done_ = true;
  if (kind_ == Kind::kNone) return;
  --db_->depth;
  // After some failures (SQLITE_FULL, I/O errors) SQLite has already rolled back the whole
  // transaction; then there is nothing left to undo and these statements fail harmlessly.
  if (kind_ == Kind::kTop) {
    if (!sqlite3_get_autocommit(db_->handle())) (void)db_->Exec("ROLLBACK", operation_);
  } else {
    (void)db_->Exec("ROLLBACK TO probecal_nested; RELEASE probecal_nested", operation_);
  }
}

Transaction::~Transaction() { Rollback(); }

}  // namespace probecal::calibration::store
