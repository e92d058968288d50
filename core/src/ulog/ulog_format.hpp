// ULog format definitions ('F' messages: "name:type field;type[n] field;..."), the primitive
// types and the flattening of a format into fixed-offset leaf fields for decoding 'D' payloads.
// Internal to the ULog reader. Sizes are computed first (memoised, cheap); the flat layout of a
// format is built only on demand and cached, because its size in memory follows the format size
// and not the few bytes of its definition.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace probecal::ulog::detail {

enum class BaseType : std::uint8_t {
  kInt8,
  kUInt8,
  kInt16,
  kUInt16,
  kInt32,
  kUInt32,
  kInt64,
  kUInt64,
  kFloat,
  kDouble,
  kBool,
  kChar,
  kNested,
};

std::optional<BaseType> ParsePrimitive(std::string_view name);
std::size_t PrimitiveSize(BaseType type);

// "float[4] q" or "char[10] sys_name": a type with an optional array length and a name.
struct TypedName {
  BaseType type = BaseType::kNested;
  std::string_view type_name;  // the nested type's name when type == kNested
  std::uint32_t count = 1;
  bool is_array = false;
  std::string_view name;
};
// Parses "type name" / "type[n] name" (n in 0..65535, name non-empty without spaces). PX4 writes
// "char[0] key" info for empty values; formats refuse n = 0.
std::optional<TypedName> ParseTypedName(std::string_view text);

struct FieldDef {
  BaseType type = BaseType::kNested;
  std::string nested_type;
  std::uint32_t count = 1;
  bool is_array = false;
  std::string name;
  [[nodiscard]] bool IsPadding() const { return name.starts_with("_padding"); }
};

struct FormatDef {
  std::string name;
  std::vector<FieldDef> fields;
};

// Parses the payload of an 'F' message; nullopt when it is not a valid definition.
std::optional<FormatDef> ParseFormat(std::string_view text);

// One decodable leaf of a flattened format.
struct FlatField {
  std::uint32_t offset = 0;
  BaseType type = BaseType::kUInt8;
  std::uint32_t text_length = 0;  // char arrays: number of chars (one text column)
  std::string name;
};

struct Layout {
  std::vector<FlatField> fields;
  int timestamp_field = -1;  // index in `fields` of the top-level "timestamp", or -1
};

struct FormatSizes {
  std::size_t full = 0;    // the struct as nested in another one
  std::size_t logged = 0;  // a top-level 'D' payload: without trailing padding fields
};

class FormatRegistry {
 public:
  FormatRegistry(int max_depth, std::size_t max_name_length)
      : max_depth_(max_depth), max_name_length_(max_name_length) {}

  // Adds a definition; false (and nothing changes) if the name is already defined.
  bool Add(FormatDef format);
  [[nodiscard]] bool Has(std::string_view name) const { return Index(name) >= 0; }
  [[nodiscard]] int Index(std::string_view name) const;
  [[nodiscard]] const std::string& Name(int index) const {
    return entries_[static_cast<std::size_t>(index)].def.name;
  }

  // Sizes of format `index`; nullopt when it cannot be laid out (undefined nested type, nesting
  // deeper than the limit or circular, larger than a ULog message can hold, or empty).
  std::optional<FormatSizes> Sizes(int index);
  // The flat layout of format `index` (built once); nullptr when Sizes() fails or a column name
  // would exceed the length limit.
  const Layout* LayoutOf(int index);

 private:
  struct Entry {
    FormatDef def;
    int size_state = 0;  // 0 unknown, 1 computing, 2 done, 3 failed
    FormatSizes sizes;
    int layout_state = 0;  // 0 not built, 2 built, 3 failed
    std::unique_ptr<Layout> layout;
  };
  std::optional<std::size_t> FullSize(int index, int depth);
  bool Flatten(int index, std::uint32_t base, const std::string& prefix, int depth, Layout* out);

  int max_depth_;
  std::size_t max_name_length_;
  std::vector<Entry> entries_;
  std::map<std::string, int, std::less<>> by_name_;
};

// The largest payload a ULog message can carry (uint16 size) minus the 2-byte msg_id of 'D'.
inline constexpr std::size_t kMaxDataPayload = std::numeric_limits<std::uint16_t>::max() - 2;

template <class T>
inline T LoadLe(const std::uint8_t* p) {
  T value;
  std::memcpy(&value, p, sizeof(T));  // the hosts we build for are little-endian, like ULog
  return value;
}

// The value of a numeric primitive at `p` as a double (bool -> 0/1, char -> its code).
inline double ReadNumber(BaseType type, const std::uint8_t* p) {
  switch (type) {
    case BaseType::kInt8:
      return static_cast<double>(static_cast<std::int8_t>(*p));
    case BaseType::kUInt8:
    case BaseType::kChar:
      return static_cast<double>(*p);
    case BaseType::kBool:
      return *p != 0 ? 1.0 : 0.0;
    case BaseType::kInt16:
      return static_cast<double>(LoadLe<std::int16_t>(p));
    case BaseType::kUInt16:
      return static_cast<double>(LoadLe<std::uint16_t>(p));
    case BaseType::kInt32:
      return static_cast<double>(LoadLe<std::int32_t>(p));
    case BaseType::kUInt32:
      return static_cast<double>(LoadLe<std::uint32_t>(p));
    case BaseType::kInt64:
      return static_cast<double>(LoadLe<std::int64_t>(p));
    case BaseType::kUInt64:
      return static_cast<double>(LoadLe<std::uint64_t>(p));
    case BaseType::kFloat:
      return static_cast<double>(LoadLe<float>(p));
    case BaseType::kDouble:
      return LoadLe<double>(p);
    case BaseType::kNested:
      break;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace probecal::ulog::detail
