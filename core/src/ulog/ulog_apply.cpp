// What each valid ULog message adds to the FlightLog (the message was checked by Check()).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string_view>

#include "ulog_parser.hpp"
#include "ulog_values.hpp"

namespace probecal::ulog::detail {
namespace {

std::string_view AsText(std::span<const std::uint8_t> bytes) {
  return {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
}

std::string_view CutAtNul(std::string_view text) { return text.substr(0, text.find('\0')); }

std::string_view TrimTrailing(std::string_view text) {
  while (!text.empty() && (text.back() == '\0' || text.back() == '\n' || text.back() == '\r' ||
                           text.back() == '\t' || text.back() == ' ')) {
    text.remove_suffix(1);
  }
  return text;
}

// PX4 log levels are the ASCII digits of the Linux kernel levels.
const char* LevelName(std::uint8_t level) {
  static constexpr const char* kNames[8] = {"EMERG",   "ALERT",  "CRIT", "ERROR",
                                            "WARNING", "NOTICE", "INFO", "DEBUG"};
  return kNames[(level - '0') & 7];
}

std::string SecondsText(double seconds) {
  char buffer[48];
  std::snprintf(buffer, sizeof(buffer), "%.6f s", seconds);
  return buffer;
}

}  // namespace

void Parser::Apply(std::uint8_t type, std::span<const std::uint8_t> payload) {
  switch (type) {
    case 'F':
      ApplyFormat(payload);
      break;
    case 'I':
      ApplyInfo(payload, false);
      break;
    case 'M':
      ApplyInfo(payload, true);
      break;
    case 'P':
      ApplyParameter(payload, false);
      break;
    case 'Q':
      ApplyParameter(payload, true);
      break;
    case 'A':
      ApplySubscription(payload);
      break;
    case 'R':
      if (const std::size_t msg_id = LoadLe<std::uint16_t>(payload.data());
          msg_id < msg_ids_.size()) {
        msg_ids_[msg_id] = -1;
      }
      break;
    case 'D':
      ApplyData(payload);
      break;
    case 'L':
      ApplyLogging(payload, false);
      break;
    case 'C':
      ApplyLogging(payload, true);
      break;
    case 'O':
      ++log_.diagnostics.dropouts;
      log_.diagnostics.dropout_ms += LoadLe<std::uint16_t>(payload.data());
      break;
    default:  // 'S': nothing to keep
      break;
  }
}

void Parser::ApplyFormat(std::span<const std::uint8_t> payload) {
  if (auto format = ParseFormat(AsText(payload))) formats_.Add(std::move(*format));
}

void Parser::ApplyInfo(std::span<const std::uint8_t> payload, bool multi) {
  const auto value = ParseKeyedValue(multi ? payload.subspan(1) : payload);
  if (!value) return;
  std::string text = ValueText(*value);
  std::string& slot = log_.info[std::string(value->key.name)];
  if (multi && !slot.empty()) {
    slot += '\n';
    slot += text;
  } else {
    slot = std::move(text);
  }
}

void Parser::ApplyParameter(std::span<const std::uint8_t> payload, bool is_default) {
  const auto value = ParseKeyedValue(is_default ? payload.subspan(1) : payload);
  if (!value) return;
  const auto number = ValueNumber(*value);
  if (!number) return;
  const std::string name(value->key.name);
  if (is_default) {
    if (!options_.default_parameters_in_info) return;
    const std::string text = ValueText(*value);
    if ((payload[0] & 1) != 0) log_.info["param_default.system." + name] = text;
    if ((payload[0] & 2) != 0) log_.info["param_default.airframe." + name] = text;
    return;
  }
  auto [it, inserted] = log_.parameters.try_emplace(name, *number);
  if (!inserted && it->second != *number && !(std::isnan(it->second) && std::isnan(*number))) {
    if (in_data_section_) {
      log_.text_messages.push_back(SecondsText(last_time_s_) + " PARAM: " + name + " = " +
                                   ValueText(*value));
    }
    it->second = *number;
  }
}

void Parser::ApplySubscription(std::span<const std::uint8_t> payload) {
  in_data_section_ = true;
  Subscription subscription;
  subscription.multi_id = payload[0];
  const std::size_t msg_id = LoadLe<std::uint16_t>(payload.data() + 1);
  const std::string_view name = AsText(payload.subspan(3));
  subscription.format = formats_.Index(name);
  subscription.wanted =
      options_.topics.empty() ||
      std::find(options_.topics.begin(), options_.topics.end(), name) != options_.topics.end();
  if (msg_id >= msg_ids_.size()) msg_ids_.resize(msg_id + 1, -1);  // at most 65536 entries
  msg_ids_[msg_id] = static_cast<int>(subscriptions_.size());
  subscriptions_.push_back(subscription);
}

int Parser::MessageFor(const Subscription& subscription) {
  const Layout& layout = *subscription.layout;
  const std::string& name = formats_.Name(subscription.format);
  const auto key = std::make_pair(name, static_cast<int>(subscription.multi_id));
  if (const auto it = message_index_.find(key); it != message_index_.end()) return it->second;
  logs::LogMessage message;
  message.name = name;
  message.instance = subscription.multi_id;
  message.columns.reserve(layout.fields.size());
  for (const FlatField& field : layout.fields) {
    logs::LogColumn column;
    column.name = field.name;
    column.is_text = field.type == BaseType::kChar;
    if (options_.infer_units) column.unit = InferULogUnit(field.name);
    message.columns.push_back(std::move(column));
  }
  const int index = static_cast<int>(log_.messages.size());
  log_.messages.push_back(std::move(message));
  message_index_.emplace(key, index);
  return index;
}

void Parser::ApplyData(std::span<const std::uint8_t> payload) {
  Subscription& subscription = subscriptions_[static_cast<std::size_t>(
      SubscriptionOf(LoadLe<std::uint16_t>(payload.data())))];
  if (!subscription.wanted) return;
  if (subscription.layout == nullptr) {
    if (!subscription.layout_failed) {
      subscription.layout = formats_.LayoutOf(subscription.format);
      subscription.layout_failed = subscription.layout == nullptr;
    }
    if (subscription.layout == nullptr) {
      ++log_.diagnostics.unknown_records;
      log_.diagnostics.skipped_bytes += kMessageHeaderSize + payload.size();
      return;
    }
  }
  if (subscription.message < 0) subscription.message = MessageFor(subscription);
  logs::LogMessage& message = log_.messages[static_cast<std::size_t>(subscription.message)];
  const Layout& layout = *subscription.layout;
  const std::uint8_t* row = payload.data() + 2;  // Check() made sure the row is long enough
  for (std::size_t i = 0; i < layout.fields.size(); ++i) {
    const FlatField& field = layout.fields[i];
    logs::LogColumn& column = message.columns[i];
    if (field.type == BaseType::kChar) {
      column.text.emplace_back(CutAtNul(
          std::string_view(reinterpret_cast<const char*>(row + field.offset), field.text_length)));
    } else {
      column.values.push_back(ReadNumber(field.type, row + field.offset));
    }
  }
  double time_s = std::numeric_limits<double>::quiet_NaN();
  if (layout.timestamp_field >= 0) {
    const FlatField& stamp = layout.fields[static_cast<std::size_t>(layout.timestamp_field)];
    time_s = ReadNumber(stamp.type, row + stamp.offset) * 1e-6;
    last_time_s_ = time_s;
  }
  message.time_s.push_back(time_s);
}

void Parser::ApplyLogging(std::span<const std::uint8_t> payload, bool tagged) {
  const std::size_t stamp_at = tagged ? 3 : 1;
  const double time_s =
      static_cast<double>(LoadLe<std::uint64_t>(payload.data() + stamp_at)) * 1e-6;
  const std::string_view text = TrimTrailing(AsText(payload.subspan(stamp_at + 8)));
  std::string line = SecondsText(time_s) + ' ' + LevelName(payload[0]);
  if (tagged) line += " tag " + std::to_string(LoadLe<std::uint16_t>(payload.data() + 1));
  line += ": ";
  line += text;
  log_.text_messages.push_back(std::move(line));
}

void Parser::Finish() {
  std::stable_sort(log_.messages.begin(), log_.messages.end(),
                   [](const logs::LogMessage& a, const logs::LogMessage& b) {
                     return a.name != b.name ? a.name < b.name : a.instance < b.instance;
                   });
}

}  // namespace probecal::ulog::detail
