// ReadULog: the file header, the flag bits, the message framing over the main part and the
// appended parts, and the recovery search (rules in ulog_reader.hpp).
#include "probecal/core/ulog/ulog_reader.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>

#include "ulog_parser.hpp"

namespace probecal::ulog {

Status ULogReadOptions::Validate() const {
  if (max_nesting_depth < 1 || max_nesting_depth > 32) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "ULogReadOptions.max_nesting_depth must be in 1..32, got " +
                         std::to_string(max_nesting_depth));
  }
  if (max_field_name_length < 16 || max_field_name_length > 4096) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "ULogReadOptions.max_field_name_length must be in 16..4096, got " +
                         std::to_string(max_field_name_length));
  }
  for (const std::string& topic : topics) {
    if (topic.empty()) {
      return MakeError(ErrorCode::kInvalidArgument, "ULogReadOptions.topics has an empty name");
    }
  }
  return {};
}

Result<logs::FlightLog> ReadULog(std::string_view bytes, const ULogReadOptions& options) {
  if (auto valid = options.Validate(); !valid) return std::unexpected(valid.error());
  detail::Parser parser(bytes, options);
  return parser.Run();
}

namespace detail {
namespace {

std::unexpected<Error> ErrorAt(ErrorCode code, std::size_t offset, std::string message) {
  return std::unexpected(Error{code, std::move(message), {}, 0, static_cast<std::int64_t>(offset)});
}

constexpr std::uint8_t kFileMagic[7] = {'U', 'L', 'o', 'g', 0x01, 0x12, 0x35};
constexpr std::uint8_t kIncompatDataAppended = 0x01;

}  // namespace

Parser::Parser(std::string_view bytes, const ULogReadOptions& options)
    : bytes_(bytes),
      data_(reinterpret_cast<const std::uint8_t*>(bytes.data())),
      options_(options),
      formats_(options.max_nesting_depth, options.max_field_name_length) {
  log_.format = "ulog";
  log_.diagnostics.bytes = bytes.size();
}

std::span<const std::uint8_t> Parser::Payload(std::size_t pos, std::size_t size) const {
  return {data_ + pos + kMessageHeaderSize, size};
}

Status Parser::ReadHeader() {
  if (bytes_.size() < kHeaderSize) {
    return ErrorAt(ErrorCode::kParse, 0,
                   "not a ULog file: " + std::to_string(bytes_.size()) +
                       " bytes, shorter than the 16-byte ULog header");
  }
  if (std::memcmp(data_, kFileMagic, sizeof(kFileMagic)) != 0) {
    return ErrorAt(ErrorCode::kParse, 0,
                   "not a ULog file: the header does not start with the magic 'ULog' 01 12 35");
  }
  log_.info["ulog_version"] = std::to_string(data_[7]);
  log_.info["ulog_start_time_us"] = std::to_string(LoadLe<std::uint64_t>(data_ + 8));
  return {};
}

// The optional flag-bits message, which must directly follow the header. Unknown incompatible
// bits mean the file cannot be read safely (ULog specification): an error. Appended offsets are
// kept when they lie after the flag bits, inside the input and in increasing order.
Status Parser::ReadFlagBits(std::size_t* pos) {
  const std::size_t at = *pos;
  if (at + kMessageHeaderSize > bytes_.size() || data_[at + 2] != 'B') return {};
  const std::size_t size = LoadLe<std::uint16_t>(data_ + at);
  if (size < kFlagBitsSize || at + kMessageHeaderSize + size > bytes_.size()) return {};
  const std::uint8_t* flags = data_ + at + kMessageHeaderSize;
  const std::uint8_t* compat = flags;
  const std::uint8_t* incompat = flags + 8;
  for (int i = 0; i < 8; ++i) {
    const std::uint8_t unknown = i == 0 ? incompat[0] & ~kIncompatDataAppended : incompat[i];
    if (unknown != 0) {
      char hex[8];
      std::snprintf(hex, sizeof(hex), "0x%02X", static_cast<unsigned>(unknown));
      return ErrorAt(ErrorCode::kUnsupported, at,
                     "ULog flag bits: incompat_flags[" + std::to_string(i) + "] has unknown bits " +
                         hex + " set; this reader cannot decode the file safely");
    }
  }
  log_.info["ulog_compat_flags"] = std::to_string(compat[0]);
  log_.info["ulog_incompat_flags"] = std::to_string(incompat[0]);
  *pos = at + kMessageHeaderSize + size;
  if ((incompat[0] & kIncompatDataAppended) != 0) {
    std::string listed;
    for (int i = 0; i < 3; ++i) {
      const std::uint64_t offset = LoadLe<std::uint64_t>(flags + 16 + 8 * i);
      if (offset == 0) continue;
      listed += (listed.empty() ? "" : " ") + std::to_string(offset);
      const std::size_t previous = appended_offsets_.empty() ? *pos : appended_offsets_.back();
      if (offset > previous && offset < bytes_.size()) {
        appended_offsets_.push_back(static_cast<std::size_t>(offset));
      }
    }
    log_.info["ulog_appended_offsets"] = listed;
  }
  return {};
}

bool Parser::PlausibleAt(std::size_t pos, std::size_t limit) {
  if (pos + kMessageHeaderSize > limit) return false;
  const std::size_t size = LoadLe<std::uint16_t>(data_ + pos);
  if (pos + kMessageHeaderSize + size > limit) return false;
  return Check(data_[pos + 2], Payload(pos, size), /*quick=*/true) == Problem::kNone;
}

// The first position in [from, limit) where a sync message starts, or a valid message that is
// followed by another valid one (or ends exactly at `limit`); `limit` when there is none.
std::size_t Parser::Resync(std::size_t from, std::size_t limit) {
  for (std::size_t q = from; q + kMessageHeaderSize <= limit; ++q) {
    if (q + kMessageHeaderSize + sizeof(kSyncMagic) <= limit && data_[q] == sizeof(kSyncMagic) &&
        data_[q + 1] == 0 && data_[q + 2] == 'S' &&
        std::memcmp(data_ + q + kMessageHeaderSize, kSyncMagic, sizeof(kSyncMagic)) == 0) {
      return q;
    }
    if (!PlausibleAt(q, limit)) continue;
    const std::size_t next = q + kMessageHeaderSize + LoadLe<std::uint16_t>(data_ + q);
    if (next == limit || PlausibleAt(next, limit)) return q;
  }
  return limit;
}

Result<logs::FlightLog> Parser::Run() {
  if (auto header = ReadHeader(); !header) return std::unexpected(header.error());
  std::size_t pos = kHeaderSize;
  if (auto flags = ReadFlagBits(&pos); !flags) return std::unexpected(flags.error());

  const std::size_t n = bytes_.size();
  logs::LogDiagnostics& diagnostics = log_.diagnostics;
  std::size_t region = 0;  // index of the next appended offset not yet reached
  while (pos < n) {
    while (region < appended_offsets_.size() && appended_offsets_[region] <= pos) ++region;
    const std::size_t limit = region < appended_offsets_.size() ? appended_offsets_[region] : n;
    const bool at_end = limit == n;
    if (limit - pos < kMessageHeaderSize) {
      (at_end ? diagnostics.truncated_tail : diagnostics.skipped_bytes) += limit - pos;
      pos = limit;
      continue;
    }
    const std::size_t size = LoadLe<std::uint16_t>(data_ + pos);
    const std::uint8_t type = data_[pos + 2];
    const std::size_t end = pos + kMessageHeaderSize + size;
    if (end > limit) {
      if (!at_end) {  // the writer stopped here and appended data follows: drop the cut message
        diagnostics.skipped_bytes += limit - pos;
        pos = limit;
        continue;
      }
      if (options_.recover) {
        if (const std::size_t q = Resync(pos + 1, limit); q < limit) {
          diagnostics.skipped_bytes += q - pos;
          ++diagnostics.resync_events;
          pos = q;
          continue;
        }
      }
      diagnostics.truncated_tail += n - pos;
      break;
    }
    const auto payload = Payload(pos, size);
    if (const Problem problem = Check(type, payload); problem != Problem::kNone) {
      if (!options_.recover) {
        const char printable = type >= ' ' && type <= '~' ? static_cast<char>(type) : '?';
        return ErrorAt(ErrorCode::kParse, pos,
                       std::string("invalid ULog message (type '") + printable + "', " +
                           std::to_string(size) + " bytes): " + ProblemText(problem));
      }
      if (problem == Problem::kUnknownSubscription) ++diagnostics.unknown_records;
      const std::size_t q = Resync(pos + 1, limit);
      diagnostics.skipped_bytes += q - pos;
      ++diagnostics.resync_events;
      pos = q;
      continue;
    }
    Apply(type, payload);
    pos = end;
  }
  Finish();
  return std::move(log_);
}

}  // namespace detail
}  // namespace probecal::ulog
