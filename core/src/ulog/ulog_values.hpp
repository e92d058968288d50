// Keyed values of ULog 'I' info, 'M' multi-info, 'P' parameter and 'Q' default-parameter
// messages: a length-prefixed key "type name" followed by the value bytes. Internal to the reader.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "ulog_format.hpp"

namespace probecal::ulog::detail {

struct KeyedValue {
  TypedName key;  // views into the message payload
  std::span<const std::uint8_t> value;
};

// `bytes` starts at the key_len byte. Valid when the key parses, names a primitive type (not a
// nested one) and the value is exactly count * sizeof(type) bytes long.
std::optional<KeyedValue> ParseKeyedValue(std::span<const std::uint8_t> bytes);

// Text of a value: char arrays as text (cut at the first NUL), numbers in their shortest
// round-trip decimal form, arrays as numbers separated by single spaces.
std::string ValueText(const KeyedValue& value);

// A scalar numeric value (floats through their shortest decimal form, so 0.1f -> 0.1);
// nullopt for char or arrays.
std::optional<double> ValueNumber(const KeyedValue& value);

// Shortest decimal text of a number read from a primitive at `p`.
std::string PrimitiveText(BaseType type, const std::uint8_t* p);

}  // namespace probecal::ulog::detail
