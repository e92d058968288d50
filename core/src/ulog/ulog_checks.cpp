// The validity check of every ULog message type. The same check decides whether the reader
// accepts a message and, during recovery, whether a position looks like a message header.
#include <cstring>
#include <string_view>

#include "ulog_parser.hpp"
#include "ulog_values.hpp"

namespace probecal::ulog::detail {
namespace {

bool IsLogLevel(std::uint8_t level) { return level >= '0' && level <= '7'; }

std::string_view AsText(std::span<const std::uint8_t> bytes) {
  return {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
}

// The start of a format definition: "name:" and one complete "type field;" within 512 bytes.
bool PlausibleFormatStart(std::string_view text) {
  text = text.substr(0, 512);
  const std::size_t colon = text.find(':');
  const std::size_t semicolon = text.find(';');
  if (colon == std::string_view::npos || semicolon == std::string_view::npos || semicolon < colon) {
    return false;
  }
  const auto format = ParseFormat(text.substr(0, semicolon + 1));
  return format.has_value();
}

}  // namespace

const char* ProblemText(Problem problem) {
  switch (problem) {
    case Problem::kNone:
      return "valid";
    case Problem::kUnknownType:
      return "unknown message type";
    case Problem::kMisplacedFlagBits:
      return "flag bits message not directly after the header";
    case Problem::kBadFormat:
      return "format definition does not parse (expected name:type field;...)";
    case Problem::kBadKeyedValue:
      return "key does not parse as 'type name' or the value size does not match its type";
    case Problem::kUnknownFormat:
      return "subscription to a topic without format definition";
    case Problem::kBadSize:
      return "message size does not match its type";
    case Problem::kBadSyncMagic:
      return "sync message without the sync magic";
    case Problem::kBadLogLevel:
      return "logging message with a level outside '0'..'7'";
    case Problem::kUnknownSubscription:
      return "data for a msg_id without subscription";
    case Problem::kShortData:
      return "data payload shorter than its format";
  }
  return "invalid";
}

Problem Parser::Check(std::uint8_t type, std::span<const std::uint8_t> payload, bool quick) {
  const std::size_t size = payload.size();
  switch (type) {
    case 'F':
      if (quick)
        return PlausibleFormatStart(AsText(payload)) ? Problem::kNone : Problem::kBadFormat;
      return ParseFormat(AsText(payload)) ? Problem::kNone : Problem::kBadFormat;
    case 'I':
      return ParseKeyedValue(payload) ? Problem::kNone : Problem::kBadKeyedValue;
    case 'M':  // uint8 is_continued, then a keyed value
      if (size < 2 || payload[0] > 1) return Problem::kBadKeyedValue;
      return ParseKeyedValue(payload.subspan(1)) ? Problem::kNone : Problem::kBadKeyedValue;
    case 'P':
    case 'Q': {  // 'Q': uint8 default_types (bit 0 system, bit 1 airframe), then as 'P'
      const std::size_t skip = type == 'Q' ? 1 : 0;
      if (size < skip + 1 || (type == 'Q' && payload[0] > 3)) return Problem::kBadKeyedValue;
      const auto value = ParseKeyedValue(payload.subspan(skip));
      return value && ValueNumber(*value) ? Problem::kNone : Problem::kBadKeyedValue;
    }
    case 'A': {  // uint8 multi_id, uint16 msg_id, char[] name
      if (size < 4) return Problem::kBadSize;
      return formats_.Has(AsText(payload.subspan(3))) ? Problem::kNone : Problem::kUnknownFormat;
    }
    case 'R':
    case 'O':  // uint16 msg_id / uint16 duration_ms
      return size == 2 ? Problem::kNone : Problem::kBadSize;
    case 'D': {
      if (size < 2) return Problem::kBadSize;
      const int subscription = SubscriptionOf(LoadLe<std::uint16_t>(payload.data()));
      if (subscription < 0) return Problem::kUnknownSubscription;
      const auto sizes =
          formats_.Sizes(subscriptions_[static_cast<std::size_t>(subscription)].format);
      if (sizes && size - 2 < sizes->logged) return Problem::kShortData;
      return Problem::kNone;  // a format that cannot be laid out is counted when applied
    }
    case 'L':  // uint8 level, uint64 timestamp, char[] text
      if (size < 9) return Problem::kBadSize;
      return IsLogLevel(payload[0]) ? Problem::kNone : Problem::kBadLogLevel;
    case 'C':  // uint8 level, uint16 tag, uint64 timestamp, char[] text
      if (size < 11) return Problem::kBadSize;
      return IsLogLevel(payload[0]) ? Problem::kNone : Problem::kBadLogLevel;
    case 'S':
      if (size != sizeof(kSyncMagic)) return Problem::kBadSize;
      return std::memcmp(payload.data(), kSyncMagic, sizeof(kSyncMagic)) == 0
                 ? Problem::kNone
                 : Problem::kBadSyncMagic;
    case 'B':
      return Problem::kMisplacedFlagBits;
    default:
      return Problem::kUnknownType;
  }
}

}  // namespace probecal::ulog::detail
