// Helpers shared by the probe store's sources (store_impl.hpp): the spellings of sweep statuses
// and point kinds in the database, per-channel statistics rows (point_channels, zero_channels),
// and the existence checks that turn a missing parent row into a clear error.
#include <array>
#include <cmath>

#include "store_impl.hpp"

namespace probecal::calibration {
namespace {

constexpr std::array<std::string_view, 6> kStatusNames = {"planned", "running", "interrupted",
                                                          "aborted", "failed",  "complete"};
constexpr std::array<std::string_view, 3> kKindNames = {"grid", "reference", "validation"};

}  // namespace

std::string_view ToString(SweepStatus status) {
  const auto k = static_cast<std::size_t>(status);
  return k < kStatusNames.size() ? kStatusNames[k] : std::string_view("unknown");
}

namespace store {

std::string_view ToString(PointKind kind) {
  const auto k = static_cast<std::size_t>(kind);
  return k < kKindNames.size() ? kKindNames[k] : std::string_view("unknown");
}

std::optional<PointKind> ParsePointKind(std::string_view text) {
  for (std::size_t k = 0; k < kKindNames.size(); ++k) {
    if (kKindNames[k] == text) return static_cast<PointKind>(k);
  }
  return std::nullopt;
}

std::optional<SweepStatus> ParseSweepStatus(std::string_view text) {
  for (std::size_t k = 0; k < kStatusNames.size(); ++k) {
    if (kStatusNames[k] == text) return static_cast<SweepStatus>(k);
  }
  return std::nullopt;
}

bool HasData(const ChannelStatistics& c) {
  return !std::isnan(c.mean) || !std::isnan(c.std) || !std::isnan(c.sem) || c.n != 0 ||
         c.rejected != 0;
}

Status InsertChannels(Connection& db, const char* insert_sql, std::int64_t owner_id,
                      const ChannelArray& channels, std::string_view operation) {
  for (int r = 0; r < traverse::kChannelRoleCount; ++r) {
    const ChannelStatistics& c = channels[r];
    if (!HasData(c)) continue;
    auto st = db.Prepare(insert_sql, operation);
    if (!st) return std::unexpected(st.error());
    st->Bind(1, owner_id)
        .Bind(2, traverse::ToString(static_cast<traverse::ChannelRole>(r)))
        .Bind(3, c.mean)
        .Bind(4, c.std)
        .Bind(5, c.sem)
        .Bind(6, c.n)
        .Bind(7, c.rejected);
    if (auto ok = st->Run(); !ok) return ok;
  }
  return {};
}

Status ReadChannelColumns(const Statement& st, int first, ChannelArray& channels,
                          const Connection& db, std::string_view operation) {
  const std::string role_text = st.Text(first);
  auto role = traverse::ParseChannelRole(role_text);
  if (!role) {
    return std::unexpected(db.Failure(
        ErrorCode::kParse, std::string(operation) + ": unknown channel role '" + role_text + "'"));
  }
  ChannelStatistics& c = channels[static_cast<int>(*role)];
  c.mean = st.Double(first + 1);
  c.std = st.Double(first + 2);
  c.sem = st.Double(first + 3);
  c.n = st.Int(first + 4);
  c.rejected = st.Int(first + 5);
  return {};
}

namespace {

Status RequireRow(Connection& db, const char* sql, std::int64_t id, std::string_view operation,
                  const std::string& missing) {
  auto st = db.Prepare(sql, operation);
  if (!st) return std::unexpected(st.error());
  st->Bind(1, id);
  auto row = st->Step();
  if (!row) return std::unexpected(row.error());
  if (!*row) {
    return std::unexpected(
        db.Failure(ErrorCode::kInvalidArgument, std::string(operation) + ": " + missing));
  }
  return {};
}

}  // namespace

Status RequireSweep(Connection& db, std::int64_t sweep_id, std::string_view operation) {
  return RequireRow(db, "SELECT 1 FROM sweeps WHERE id = ?1", sweep_id, operation,
                    "no sweep " + std::to_string(sweep_id));
}

Status RequireProbe(Connection& db, std::int64_t probe_id, std::string_view operation) {
  return RequireRow(db, "SELECT 1 FROM probes WHERE id = ?1", probe_id, operation,
                    "no probe id " + std::to_string(probe_id));
}

}  // namespace store

}  // namespace probecal::calibration
