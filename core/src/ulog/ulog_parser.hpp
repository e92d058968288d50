// The ULog parser behind ReadULog: framing, appended-data regions and recovery
// (ulog_reader.cpp), the validity check of each message type (ulog_checks.cpp) and what each
// message adds to the FlightLog (ulog_apply.cpp). Internal to the reader.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "probecal/core/error.hpp"
#include "probecal/core/logs/flight_log.hpp"
#include "probecal/core/ulog/ulog_reader.hpp"
#include "ulog_format.hpp"

namespace probecal::ulog::detail {

inline constexpr std::size_t kHeaderSize = 16;
inline constexpr std::size_t kMessageHeaderSize = 3;  // uint16 size, uint8 type
inline constexpr std::size_t kFlagBitsSize = 40;      // compat[8], incompat[8], offsets[3]
inline constexpr std::uint8_t kSyncMagic[8] = {0x2F, 0x73, 0x13, 0x20, 0x25, 0x0C, 0xBB, 0x12};

// Why a message is invalid (kNone: it is valid).
enum class Problem {
  kNone,
  kUnknownType,
  kMisplacedFlagBits,
  kBadFormat,
  kBadKeyedValue,
  kUnknownFormat,
  kBadSize,
  kBadSyncMagic,
  kBadLogLevel,
  kUnknownSubscription,
  kShortData,
};
const char* ProblemText(Problem problem);

class Parser {
 public:
  Parser(std::string_view bytes, const ULogReadOptions& options);
  Result<logs::FlightLog> Run();

 private:
  struct Subscription {
    bool wanted = true;
    bool layout_failed = false;
    std::uint8_t multi_id = 0;
    int format = -1;
    int message = -1;  // index in log_.messages, -1 until the first data
    const Layout* layout = nullptr;
  };

  // ulog_reader.cpp
  Status ReadHeader();
  Status ReadFlagBits(std::size_t* pos);
  [[nodiscard]] std::span<const std::uint8_t> Payload(std::size_t pos, std::size_t size) const;
  bool PlausibleAt(std::size_t pos, std::size_t limit);
  std::size_t Resync(std::size_t from, std::size_t limit);

  // ulog_checks.cpp. `quick` (the recovery search) bounds the work per position: a format
  // definition is judged by its name and first field only; the full check follows when the
  // reader resumes there.
  Problem Check(std::uint8_t type, std::span<const std::uint8_t> payload, bool quick = false);

  // ulog_apply.cpp
  void Apply(std::uint8_t type, std::span<const std::uint8_t> payload);
  void ApplyFormat(std::span<const std::uint8_t> payload);
  void ApplyInfo(std::span<const std::uint8_t> payload, bool multi);
  void ApplyParameter(std::span<const std::uint8_t> payload, bool is_default);
  void ApplySubscription(std::span<const std::uint8_t> payload);
  void ApplyData(std::span<const std::uint8_t> payload);
  void ApplyLogging(std::span<const std::uint8_t> payload, bool tagged);
  int MessageFor(const Subscription& subscription);
  void Finish();

  std::string_view bytes_;
  const std::uint8_t* data_;
  const ULogReadOptions& options_;
  FormatRegistry formats_;
  [[nodiscard]] int SubscriptionOf(std::size_t msg_id) const {
    return msg_id < msg_ids_.size() ? msg_ids_[msg_id] : -1;
  }

  std::vector<Subscription> subscriptions_;  // one per 'A' message
  std::vector<int> msg_ids_;                 // msg_id -> index in subscriptions_ or -1
  std::map<std::pair<std::string, int>, int> message_index_;
  std::vector<std::size_t> appended_offsets_;
  bool in_data_section_ = false;
  double last_time_s_ = 0.0;  // of the last logging message, for parameter-change notes
  logs::FlightLog log_;
};

}  // namespace probecal::ulog::detail
