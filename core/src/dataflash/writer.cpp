#include <cmath>
#include <cstring>
#include <limits>

#include "format_chars.hpp"
#include "probecal/core/dataflash/writer.hpp"

namespace probecal::dataflash {
namespace {

using detail::FieldKind;

constexpr std::uint8_t kFmtId = 0x80;
constexpr std::uint8_t kUnitId = 177, kFmtuId = 178, kMultId = 179;
constexpr char kUnitIds[] = "-?AadbkDeEGhiJlLmnoO%SsqrUuvPwWXYz#";
constexpr char kMultIds[] = "-?210ABCDEFGI!/";

template <class T>
void Put(std::string& out, T value) {
  char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  out.append(raw, sizeof(T));
}

void PutText(std::string& out, std::string_view text, std::size_t size) {
  std::string padded(size, '\0');
  std::memcpy(padded.data(), text.data(), std::min(size, text.size()));
  out += padded;
}

bool Printable(std::string_view text) {
  for (const char c : text) {
    if (c < 0x20 || c > 0x7E) return false;
  }
  return true;
}

template <class T>
Status PutInteger(std::string& out, double raw, std::string_view field) {
  const double rounded = std::nearbyint(raw);
  // [min, 2^digits): the upper bound is exact in double for every width, so the cast is defined.
  const double upper = std::ldexp(1.0, std::numeric_limits<T>::digits);
  if (!(rounded >= static_cast<double>(std::numeric_limits<T>::min()) && rounded < upper)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "DataFlash writer: " + std::string(field) + ": value out of range");
  }
  Put<T>(out, static_cast<T>(rounded));
  return {};
}

}  // namespace

DataFlashWriter::DataFlashWriter(DataFlashWriterOptions options) : options_(options) {
  WriteFmt(kFmtId, 89, "FMT", "BBnNZ", "Type,Length,Name,Format,Columns");
  if (!options_.write_units) return;
  WriteFmt(kUnitId, 76, "UNIT", "QbZ", "TimeUS,Id,Label");
  WriteFmt(kFmtuId, 44, "FMTU", "QBNN", "TimeUS,FmtType,UnitIds,MultIds");
  WriteFmt(kMultId, 20, "MULT", "Qbd", "TimeUS,Id,Mult");
  for (const char* id = kUnitIds; *id != '\0'; ++id) {
    bytes_ += "\xA3\x95";
    bytes_ += static_cast<char>(kUnitId);
    Put<std::uint64_t>(bytes_, 0);
    bytes_ += *id;
    PutText(bytes_, detail::StandardUnitLabel(*id), 64);
  }
  for (const char* id = kMultIds; *id != '\0'; ++id) {
    bytes_ += "\xA3\x95";
    bytes_ += static_cast<char>(kMultId);
    Put<std::uint64_t>(bytes_, 0);
    bytes_ += *id;
    Put<double>(bytes_, detail::StandardMultiplier(*id));
  }
}

void DataFlashWriter::WriteFmt(std::uint8_t id, std::size_t length, std::string_view name,
                               std::string_view format, std::string_view columns) {
  bytes_ += "\xA3\x95";
  bytes_ += static_cast<char>(kFmtId);
  bytes_ += static_cast<char>(id);
  bytes_ += static_cast<char>(length);
  PutText(bytes_, name, 4);
  PutText(bytes_, format, 16);
  PutText(bytes_, columns, 64);
}

Status DataFlashWriter::Define(const DataFlashMessageSpec& spec) {
  const auto fail = [&](const std::string& why) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "DataFlash writer: message '" + spec.name + "': " + why);
  };
  if (spec.name.empty() || spec.name.size() > 4 || !Printable(spec.name)) {
    return fail("name must be 1-4 printable characters");
  }
  if (types_.contains(spec.name)) return fail("defined twice");
  if (spec.format.empty() || spec.format.size() > 16) return fail("format must be 1-16 chars");
  if (spec.columns.size() != spec.format.size()) return fail("one column label per field");
  std::string columns_csv;
  for (const std::string& column : spec.columns) {
    if (column.empty() || column.find(',') != std::string::npos || !Printable(column)) {
      return fail("column labels must be printable, non-empty and without ','");
    }
    if (!columns_csv.empty()) columns_csv += ',';
    columns_csv += column;
  }
  if (columns_csv.size() > 64) return fail("column labels longer than 64 characters");
  const bool units = !spec.units.empty();
  if (units &&
      (spec.units.size() != spec.format.size() || spec.multipliers.size() != spec.format.size())) {
    return fail("units and multipliers need one id per field");
  }
  if (!units && !spec.multipliers.empty()) return fail("multipliers without units");
  Type type;
  type.format = spec.format;
  type.columns_csv = columns_csv;
  std::size_t length = 3;
  for (std::size_t k = 0; k < spec.format.size(); ++k) {
    const detail::FormatChar* fc = detail::LookupFormatChar(spec.format[k]);
    if (fc == nullptr)
      return fail(std::string("unknown format character '") + spec.format[k] + "'");
    length += fc->size;
    double scale = fc->scale;
    if (units) {
      if (detail::StandardUnitLabel(spec.units[k]) == nullptr) return fail("unknown unit id");
      const double m = detail::StandardMultiplier(spec.multipliers[k]);
      if (std::isnan(m)) return fail("unknown multiplier id");
      if (options_.write_units && !fc->legacy && !detail::IsText(fc->kind) && m != 0.0) scale = m;
    }
    type.scales.push_back(scale);
  }
  if (length > 255) return fail("record longer than 255 bytes");
  while (next_id_ == kFmtId || next_id_ == kUnitId || next_id_ == kFmtuId || next_id_ == kMultId) {
    ++next_id_;
  }
  if (next_id_ > 255) return fail("more than 250 message types");
  type.id = static_cast<std::uint8_t>(next_id_++);
  WriteFmt(type.id, length, spec.name, spec.format, columns_csv);
  if (units && options_.write_units) {
    bytes_ += "\xA3\x95";
    bytes_ += static_cast<char>(kFmtuId);
    Put<std::uint64_t>(bytes_, 0);
    bytes_ += static_cast<char>(type.id);
    PutText(bytes_, spec.units, 16);
    PutText(bytes_, spec.multipliers, 16);
  }
  types_.emplace(spec.name, std::move(type));
  return {};
}

Status DataFlashWriter::Append(std::string_view name, std::span<const double> values,
                               std::span<const std::string> texts) {
  const auto it = types_.find(name);
  if (it == types_.end()) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "DataFlash writer: message '" + std::string(name) + "' not defined");
  }
  const Type& type = it->second;
  std::size_t numeric = 0, text = 0;
  for (const char c : type.format) {
    const detail::FormatChar* fc = detail::LookupFormatChar(c);
    if (detail::IsText(fc->kind)) {
      ++text;
    } else {
      numeric += fc->kind == FieldKind::kI16Array32 ? 32 : 1;
    }
  }
  if (values.size() != numeric || texts.size() != text) {
    return MakeError(ErrorCode::kInvalidArgument, "DataFlash writer: " + std::string(name) +
                                                      ": expected " + std::to_string(numeric) +
                                                      " values and " + std::to_string(text) +
                                                      " texts");
  }
  std::string record = "\xA3\x95";
  record += static_cast<char>(type.id);
  std::size_t v = 0, t = 0;
  for (std::size_t k = 0; k < type.format.size(); ++k) {
    const detail::FormatChar* fc = detail::LookupFormatChar(type.format[k]);
    const double scale = type.scales[k];
    const std::string field = std::string(name) + " field " + std::to_string(k);
    Status status;
    switch (fc->kind) {
      case FieldKind::kI8:
        status = PutInteger<std::int8_t>(record, values[v++] / scale, field);
        break;
      case FieldKind::kU8:
        status = PutInteger<std::uint8_t>(record, values[v++] / scale, field);
        break;
      case FieldKind::kI16:
        status = PutInteger<std::int16_t>(record, values[v++] / scale, field);
        break;
      case FieldKind::kU16:
        status = PutInteger<std::uint16_t>(record, values[v++] / scale, field);
        break;
      case FieldKind::kI32:
        status = PutInteger<std::int32_t>(record, values[v++] / scale, field);
        break;
      case FieldKind::kU32:
        status = PutInteger<std::uint32_t>(record, values[v++] / scale, field);
        break;
      case FieldKind::kI64:
        status = PutInteger<std::int64_t>(record, values[v++] / scale, field);
        break;
      case FieldKind::kU64:
        status = PutInteger<std::uint64_t>(record, values[v++] / scale, field);
        break;
      case FieldKind::kF32:
        Put<float>(record, static_cast<float>(values[v++] / scale));
        break;
      case FieldKind::kF64:
        Put<double>(record, values[v++] / scale);
        break;
      case FieldKind::kF16:
        Put<std::uint16_t>(record, detail::DoubleToHalf(values[v++] / scale));
        break;
      case FieldKind::kChar4:
        PutText(record, texts[t++], 4);
        break;
      case FieldKind::kChar16:
        PutText(record, texts[t++], 16);
        break;
      case FieldKind::kChar64:
        PutText(record, texts[t++], 64);
        break;
      case FieldKind::kI16Array32:
        for (int j = 0; j < 32 && status; ++j) {
          status = PutInteger<std::int16_t>(record, values[v++] / scale, field);
        }
        break;
    }
    if (!status) return status;
  }
  bytes_ += record;
  return {};
}

}  // namespace probecal::dataflash
