#include "ulog_format.hpp"

#include <array>
#include <charconv>
#include <utility>

namespace probecal::ulog::detail {
namespace {

struct PrimitiveName {
  std::string_view name;
  BaseType type;
  std::size_t size;
};

constexpr std::array<PrimitiveName, 12> kPrimitives{{
    {"int8_t", BaseType::kInt8, 1},
    {"uint8_t", BaseType::kUInt8, 1},
    {"int16_t", BaseType::kInt16, 2},
    {"uint16_t", BaseType::kUInt16, 2},
    {"int32_t", BaseType::kInt32, 4},
    {"uint32_t", BaseType::kUInt32, 4},
    {"int64_t", BaseType::kInt64, 8},
    {"uint64_t", BaseType::kUInt64, 8},
    {"float", BaseType::kFloat, 4},
    {"double", BaseType::kDouble, 8},
    {"bool", BaseType::kBool, 1},
    {"char", BaseType::kChar, 1},
}};

bool IsIdentifierChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

bool IsIdentifier(std::string_view text) {
  if (text.empty()) return false;
  for (char c : text) {
    if (!IsIdentifierChar(c)) return false;
  }
  return true;
}

// Field and info names: printable ASCII without the separators of the format syntax
// (PX4 info keys such as "perf_counter_preflight-00" carry a '-').
bool IsFieldName(std::string_view text) {
  if (text.empty()) return false;
  for (char c : text) {
    if (c <= ' ' || c > '~' || c == ';' || c == ':' || c == '[' || c == ']') return false;
  }
  return true;
}

}  // namespace

std::optional<BaseType> ParsePrimitive(std::string_view name) {
  for (const auto& primitive : kPrimitives) {
    if (primitive.name == name) return primitive.type;
  }
  return std::nullopt;
}

std::size_t PrimitiveSize(BaseType type) {
  for (const auto& primitive : kPrimitives) {
    if (primitive.type == type) return primitive.size;
  }
  return 0;
}

std::optional<TypedName> ParseTypedName(std::string_view text) {
  const std::size_t space = text.find(' ');
  if (space == std::string_view::npos) return std::nullopt;
  std::string_view type = text.substr(0, space);
  TypedName out;
  out.name = text.substr(space + 1);
  if (!IsFieldName(out.name)) return std::nullopt;
  if (const std::size_t open = type.find('['); open != std::string_view::npos) {
    if (type.back() != ']' || open + 2 >= type.size()) return std::nullopt;
    const std::string_view digits = type.substr(open + 1, type.size() - open - 2);
    unsigned long count = 0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), count);
    if (ec != std::errc() || end != digits.data() + digits.size()) return std::nullopt;
    if (count > std::numeric_limits<std::uint16_t>::max()) return std::nullopt;  // 0: info only
    out.count = static_cast<std::uint32_t>(count);
    out.is_array = true;
    type = type.substr(0, open);
  }
  if (!IsIdentifier(type)) return std::nullopt;
  if (auto primitive = ParsePrimitive(type)) {
    out.type = *primitive;
  } else {
    out.type = BaseType::kNested;
    out.type_name = type;
  }
  return out;
}

std::optional<FormatDef> ParseFormat(std::string_view text) {
  const std::size_t colon = text.find(':');
  if (colon == std::string_view::npos) return std::nullopt;
  FormatDef format;
  format.name = std::string(text.substr(0, colon));
  if (!IsIdentifier(format.name)) return std::nullopt;
  std::string_view rest = text.substr(colon + 1);
  while (!rest.empty()) {
    const std::size_t semicolon = rest.find(';');
    const std::string_view item = rest.substr(0, semicolon);
    rest = semicolon == std::string_view::npos ? std::string_view{} : rest.substr(semicolon + 1);
    if (item.empty()) continue;
    const auto typed = ParseTypedName(item);
    // A zero-length array would give a nested type of size 0 (and unbounded work to flatten).
    if (!typed || typed->count == 0) return std::nullopt;
    FieldDef field;
    field.type = typed->type;
    field.nested_type = std::string(typed->type_name);
    field.count = typed->count;
    field.is_array = typed->is_array;
    field.name = std::string(typed->name);
    format.fields.push_back(std::move(field));
  }
  if (format.fields.empty()) return std::nullopt;
  return format;
}

bool FormatRegistry::Add(FormatDef format) {
  if (by_name_.contains(format.name)) return false;
  by_name_.emplace(format.name, static_cast<int>(entries_.size()));
  entries_.push_back(Entry{std::move(format), 0, {}, 0, nullptr});
  return true;
}

int FormatRegistry::Index(std::string_view name) const {
  const auto it = by_name_.find(name);
  return it == by_name_.end() ? -1 : it->second;
}

// Memoised, failures included (so a hostile set of definitions costs O(fields) once). A nesting
// deeper than the limit or a cycle fails; the size never exceeds what one message can carry.
std::optional<std::size_t> FormatRegistry::FullSize(int index, int depth) {
  Entry& entry = entries_[static_cast<std::size_t>(index)];
  if (entry.size_state == 2) return entry.sizes.full;
  if (entry.size_state != 0 || depth > max_depth_) {
    entry.size_state = 3;  // failed before, a cycle, or too deep
    return std::nullopt;
  }
  entry.size_state = 1;
  // The recursion reads other entries but never adds any, so `entry` stays valid.
  std::size_t total = 0;
  std::size_t logged = 0;
  for (const FieldDef& field : entry.def.fields) {
    std::size_t element = PrimitiveSize(field.type);
    if (field.type == BaseType::kNested) {
      const int nested = Index(field.nested_type);
      const auto size = nested < 0 ? std::nullopt : FullSize(nested, depth + 1);
      if (!size) {
        entry.size_state = 3;
        return std::nullopt;
      }
      element = *size;
    }
    total += element * field.count;
    if (total > kMaxDataPayload) {
      entry.size_state = 3;
      return std::nullopt;
    }
    if (!field.IsPadding()) logged = total;
  }
  entry.size_state = 2;
  entry.sizes = FormatSizes{total, logged};
  return total;
}

std::optional<FormatSizes> FormatRegistry::Sizes(int index) {
  if (index < 0 || static_cast<std::size_t>(index) >= entries_.size()) return std::nullopt;
  if (!FullSize(index, 0)) return std::nullopt;
  return entries_[static_cast<std::size_t>(index)].sizes;
}

bool FormatRegistry::Flatten(int index, std::uint32_t base, const std::string& prefix, int depth,
                             Layout* out) {
  if (depth > max_depth_) return false;
  const auto sizes = Sizes(index);
  if (!sizes) return false;
  std::uint32_t offset = base;
  const FormatDef& def = entries_[static_cast<std::size_t>(index)].def;
  for (const FieldDef& field : def.fields) {
    const std::size_t element = field.type == BaseType::kNested
                                    ? Sizes(Index(field.nested_type))->full
                                    : PrimitiveSize(field.type);
    const auto span = static_cast<std::uint32_t>(element * field.count);
    if (field.IsPadding()) {
      offset += span;
      continue;
    }
    // "name[65535]" plus the prefix: refuse names beyond the limit before building them.
    if (prefix.size() + field.name.size() + 8 > max_name_length_) return false;
    std::string name = prefix + field.name;
    if (field.type == BaseType::kChar) {
      out->fields.push_back(FlatField{offset, BaseType::kChar, field.count, std::move(name)});
    } else if (field.type != BaseType::kNested) {
      if (depth == 0 && !field.is_array && field.name == "timestamp") {
        out->timestamp_field = static_cast<int>(out->fields.size());
      }
      for (std::uint32_t i = 0; i < field.count; ++i) {
        std::string element_name = field.is_array ? name + '[' + std::to_string(i) + ']' : name;
        out->fields.push_back(FlatField{offset + i * static_cast<std::uint32_t>(element),
                                        field.type, 0, std::move(element_name)});
      }
    } else {
      const int nested = Index(field.nested_type);
      for (std::uint32_t i = 0; i < field.count; ++i) {
        const std::string nested_prefix =
            (field.is_array ? name + '[' + std::to_string(i) + ']' : name) + '.';
        if (!Flatten(nested, offset + i * static_cast<std::uint32_t>(element), nested_prefix,
                     depth + 1, out)) {
          return false;
        }
      }
    }
    offset += span;
  }
  return true;
}

const Layout* FormatRegistry::LayoutOf(int index) {
  if (index < 0 || static_cast<std::size_t>(index) >= entries_.size()) return nullptr;
  {
    Entry& entry = entries_[static_cast<std::size_t>(index)];
    if (entry.layout_state == 2) return entry.layout.get();
    if (entry.layout_state == 3) return nullptr;
  }
  auto layout = std::make_unique<Layout>();
  const bool ok = Flatten(index, 0, std::string{}, 0, layout.get());
  Entry& entry = entries_[static_cast<std::size_t>(index)];
  entry.layout_state = ok ? 2 : 3;
  if (ok) entry.layout = std::move(layout);
  return entry.layout.get();
}

}  // namespace probecal::ulog::detail
