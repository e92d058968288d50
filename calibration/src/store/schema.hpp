// Private to the probe store: the schema migrations (resources/sql/NNN_*.sql, embedded into the
// library at build time by this folder's CMakeLists.txt) and the opening sequence that checks the
// file is a probecal database, sets the connection pragmas and migrates it.
#pragma once

#include <cstdint>
#include <span>

#include "db.hpp"

namespace probecal::calibration::store {

// PRAGMA application_id of every probecal database: "PCAL" as a big-endian 32-bit integer.
inline constexpr std::int32_t kApplicationId = 0x5043414C;
inline constexpr int kBusyTimeoutMs = 5000;

struct Migration {
  int version;              // the user_version the database has after this migration
  const char* file;         // e.g. "001_initial.sql"
  const char* sql;          // the file's text
  const char* set_version;  // "PRAGMA user_version = <version>" (generated: no SQL is built)
};

// All migrations, ascending; Migrations()[k].version == k + 1 (checked by CMake).
std::span<const Migration> Migrations();
inline int CurrentSchemaVersion() { return static_cast<int>(Migrations().size()); }

// Busy timeout, refusal of foreign, non-SQLite and newer files (before anything is written),
// WAL journal, foreign keys, synchronous=NORMAL, then every pending migration in its own
// transaction. Returns the schema version the database has now.
Result<int> PrepareDatabase(Connection& db);

}  // namespace probecal::calibration::store
