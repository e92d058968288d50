#include "ulog_values.hpp"

#include <charconv>
#include <cstdlib>
#include <string_view>

namespace probecal::ulog::detail {
namespace {

template <class T>
std::string ToChars(T value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

}  // namespace

std::optional<KeyedValue> ParseKeyedValue(std::span<const std::uint8_t> bytes) {
  if (bytes.empty()) return std::nullopt;
  const std::size_t key_length = bytes[0];
  if (key_length == 0 || 1 + key_length > bytes.size()) return std::nullopt;
  const std::string_view key(reinterpret_cast<const char*>(bytes.data() + 1), key_length);
  auto typed = ParseTypedName(key);
  if (!typed || typed->type == BaseType::kNested) return std::nullopt;
  const auto value = bytes.subspan(1 + key_length);
  if (value.size() != PrimitiveSize(typed->type) * typed->count) return std::nullopt;
  return KeyedValue{*typed, value};
}

std::string PrimitiveText(BaseType type, const std::uint8_t* p) {
  switch (type) {
    case BaseType::kInt8:
      return ToChars(static_cast<int>(static_cast<std::int8_t>(*p)));
    case BaseType::kUInt8:
    case BaseType::kChar:
      return ToChars(static_cast<unsigned>(*p));
    case BaseType::kBool:
      return *p != 0 ? "1" : "0";
    case BaseType::kInt16:
      return ToChars(LoadLe<std::int16_t>(p));
    case BaseType::kUInt16:
      return ToChars(LoadLe<std::uint16_t>(p));
    case BaseType::kInt32:
      return ToChars(LoadLe<std::int32_t>(p));
    case BaseType::kUInt32:
      return ToChars(LoadLe<std::uint32_t>(p));
    case BaseType::kInt64:
      return ToChars(LoadLe<std::int64_t>(p));
    case BaseType::kUInt64:
      return ToChars(LoadLe<std::uint64_t>(p));
    case BaseType::kFloat:
      return ToChars(LoadLe<float>(p));
    case BaseType::kDouble:
      return ToChars(LoadLe<double>(p));
    case BaseType::kNested:
      break;
  }
  return {};
}

std::string ValueText(const KeyedValue& value) {
  if (value.key.type == BaseType::kChar) {
    std::string_view text(reinterpret_cast<const char*>(value.value.data()), value.value.size());
    return std::string(text.substr(0, text.find('\0')));
  }
  const std::size_t size = PrimitiveSize(value.key.type);
  std::string out;
  for (std::size_t i = 0; i + size <= value.value.size(); i += size) {
    if (!out.empty()) out += ' ';
    out += PrimitiveText(value.key.type, value.value.data() + i);
  }
  return out;
}

std::optional<double> ValueNumber(const KeyedValue& value) {
  if (value.key.is_array || value.key.type == BaseType::kChar) return std::nullopt;
  if (value.key.type == BaseType::kFloat) {
    // 23.0f stays 23, 0.1f becomes 0.1 rather than 0.10000000149011612.
    const std::string text = PrimitiveText(BaseType::kFloat, value.value.data());
    double parsed = 0.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), parsed);
    if (ec == std::errc() && end == text.data() + text.size()) return parsed;
  }
  return ReadNumber(value.key.type, value.value.data());
}

}  // namespace probecal::ulog::detail
