// Private to the probe store: ProbeStore::Impl (one connection and the schema version) and the
// small helpers the store's source files share (enum spellings, channel-statistics rows).
#pragma once

#include <functional>

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "db.hpp"
#include "probecal/calibration/probe_store.hpp"

namespace probecal::calibration {

struct ProbeStore::Impl {
  explicit Impl(store::Connection connection) : db(std::move(connection)) {}
  store::Connection db;
  int schema_version = 0;
  std::function<void()> before_commit;  // crash tests only
};

namespace store {

using ChannelArray = std::array<ChannelStatistics, traverse::kChannelRoleCount>;

std::string_view ToString(PointKind kind);  // "grid" | "reference" | "validation"
std::optional<PointKind> ParsePointKind(std::string_view text);
std::optional<SweepStatus> ParseSweepStatus(std::string_view text);

// A channel worth a row: anything differs from the default ChannelStatistics.
bool HasData(const ChannelStatistics& c);

// Inserts the rows of `channels` into `table` (point_channels or zero_channels) for `owner_id`.
Status InsertChannels(Connection& db, const char* insert_sql, std::int64_t owner_id,
                      const ChannelArray& channels, std::string_view operation);

// Reads role, mean, std, sem, n, rejected from columns first..first+5 into `channels`.
Status ReadChannelColumns(const Statement& st, int first, ChannelArray& channels,
                          const Connection& db, std::string_view operation);

// kInvalidArgument "no sweep N" / "no probe id N" unless the row exists.
Status RequireSweep(Connection& db, std::int64_t sweep_id, std::string_view operation);
Status RequireProbe(Connection& db, std::int64_t probe_id, std::string_view operation);

}  // namespace store
}  // namespace probecal::calibration
