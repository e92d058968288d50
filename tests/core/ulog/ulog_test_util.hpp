// Helpers of the ULog tests: the real fixtures, lookups in a FlightLog (FlightLog::Find belongs to
// the logs area and is not linked here) and a builder of synthetic ULog bytes.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "probecal/core/file_io.hpp"
#include "probecal/core/logs/flight_log.hpp"

namespace probecal::ulog::testing {

inline std::string FixturePath(const std::string& name) {
  return std::string(PROBECAL_TEST_DATA_DIR) + "/flight/px4/" + name;
}

inline std::string LoadFixture(const std::string& name) {
  auto bytes = ReadFileBytes(FixturePath(name));
  return bytes ? *bytes : std::string{};
}

inline const logs::LogMessage* FindTopic(const logs::FlightLog& log, const std::string& name,
                                         int instance = 0) {
  for (const auto& message : log.messages) {
    if (message.name == name && message.instance == instance) return &message;
  }
  return nullptr;
}

inline const logs::LogColumn* FindColumn(const logs::LogMessage& message, const std::string& name) {
  for (const auto& column : message.columns) {
    if (column.name == name) return &column;
  }
  return nullptr;
}

// Little-endian ULog bytes, message by message.
class ULogBuilder {
 public:
  explicit ULogBuilder(std::uint8_t version = 1, std::uint64_t start_us = 1000) {
    bytes_ = std::string("ULog\x01\x12\x35", 7);
    bytes_.push_back(static_cast<char>(version));
    Append(start_us);
  }
  // Flag bits: incompat[0] and up to three appended offsets.
  ULogBuilder& FlagBits(std::uint8_t incompat0 = 0, std::vector<std::uint64_t> offsets = {}) {
    std::string payload(16, '\0');
    payload[8] = static_cast<char>(incompat0);
    offsets.resize(3, 0);
    for (std::uint64_t offset : offsets) payload += Le(offset);
    return Message('B', payload);
  }
  ULogBuilder& Format(std::string_view text) { return Message('F', std::string(text)); }
  ULogBuilder& Info(std::string_view key, std::string_view value) {
    return Message('I', Keyed(key, value));
  }
  ULogBuilder& MultiInfo(bool continued, std::string_view key, std::string_view value) {
    return Message('M', std::string(1, continued ? '\1' : '\0') + Keyed(key, value));
  }
  ULogBuilder& ParamFloat(std::string_view name, float value) {
    return Message('P', Keyed("float " + std::string(name), Le(value)));
  }
  ULogBuilder& ParamInt(std::string_view name, std::int32_t value) {
    return Message('P', Keyed("int32_t " + std::string(name), Le(value)));
  }
  ULogBuilder& DefaultParamInt(std::uint8_t types, std::string_view name, std::int32_t value) {
    return Message('Q', std::string(1, static_cast<char>(types)) +
                            Keyed("int32_t " + std::string(name), Le(value)));
  }
  ULogBuilder& Subscribe(std::uint8_t multi_id, std::uint16_t msg_id, std::string_view topic) {
    return Message('A',
                   std::string(1, static_cast<char>(multi_id)) + Le(msg_id) + std::string(topic));
  }
  ULogBuilder& Remove(std::uint16_t msg_id) { return Message('R', Le(msg_id)); }
  ULogBuilder& Data(std::uint16_t msg_id, std::string_view row) {
    return Message('D', Le(msg_id) + std::string(row));
  }
  ULogBuilder& Logging(char level, std::uint64_t time_us, std::string_view text) {
    return Message('L', std::string(1, level) + Le(time_us) + std::string(text));
  }
  ULogBuilder& Tagged(char level, std::uint16_t tag, std::uint64_t time_us, std::string_view text) {
    return Message('C', std::string(1, level) + Le(tag) + Le(time_us) + std::string(text));
  }
  ULogBuilder& Sync() { return Message('S', std::string("\x2F\x73\x13\x20\x25\x0C\xBB\x12", 8)); }
  ULogBuilder& Dropout(std::uint16_t ms) { return Message('O', Le(ms)); }
  ULogBuilder& Message(char type, const std::string& payload) {
    Append(static_cast<std::uint16_t>(payload.size()));
    bytes_.push_back(type);
    bytes_ += payload;
    return *this;
  }
  ULogBuilder& Raw(std::string_view raw) {
    bytes_ += raw;
    return *this;
  }
  [[nodiscard]] const std::string& bytes() const { return bytes_; }
  [[nodiscard]] std::size_t size() const { return bytes_.size(); }

  template <class T>
  static std::string Le(T value) {
    std::string out(sizeof(T), '\0');
    std::memcpy(out.data(), &value, sizeof(T));
    return out;
  }
  static std::string Keyed(std::string_view key, std::string_view value) {
    return std::string(1, static_cast<char>(key.size())) + std::string(key) + std::string(value);
  }

 private:
  template <class T>
  void Append(T value) {
    bytes_ += Le(value);
  }
  std::string bytes_;
};

}  // namespace probecal::ulog::testing
