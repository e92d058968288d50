// Pass 2 of the DataFlash reader: column layouts from the definitions, one slot (LogMessage) per
// (definition, instance) with its rows counted first, then a tight decoding loop over the records
// found by the framing pass; finally PARM/MSG/VER into parameters, text and info.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "reader_internal.hpp"

namespace probecal::dataflash {

Status DataFlashReadOptions::Validate() const {
  if (header_search_bytes < detail::kFmtLength) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "DataFlashReadOptions: header_search_bytes must be at least 89 (one FMT)");
  }
  return {};
}

namespace detail {

namespace {

// The log's MULT value for `id`; for the standard ids the exact decimal value when the log's
// agrees to float precision (ArduPilot stores e.g. 1e-6 as the double of a float,
// 9.99999997e-07, which would turn TimeUS 4069053 into 4.06905298 s).
double EffectiveMultiplier(const Framing& framing, char id) {
  const auto index = static_cast<unsigned char>(id);
  const double standard = StandardMultiplier(id);
  if (!framing.has_multiplier[index]) return standard;
  const double logged = framing.multipliers[index];
  if (std::isfinite(standard) && std::abs(logged - standard) <= 1e-6 * std::abs(standard)) {
    return standard;
  }
  return logged;
}

}  // namespace

void FinaliseDefinitions(Framing& framing, const DataFlashReadOptions& options) {
  std::vector<bool> used(framing.defs.size(), false);
  for (const RecordRef& record : framing.records) used[record.index] = true;
  for (std::size_t d = 0; d < framing.defs.size(); ++d) {
    if (!used[d]) continue;  // defined but never logged: no message, no column layout needed
    Definition& def = framing.defs[d];
    std::uint16_t offset = 0;
    bool legacy_gps = def.name.starts_with("GPS");
    if (legacy_gps) {
      const auto has = [&](const char* label) {
        return std::find(def.labels.begin(), def.labels.end(), label) != def.labels.end();
      };
      legacy_gps = has("TimeMS") && has("T") && has("Week");
    }
    for (std::size_t k = 0; k < def.format.size(); ++k) {
      const FormatChar& fc = *LookupFormatChar(def.format[k]);
      const std::string& label = def.labels[k];
      const char unit_id = def.has_fmtu && k < def.unit_ids.size() ? def.unit_ids[k] : '\0';
      const char mult_id = def.has_fmtu && k < def.mult_ids.size() ? def.mult_ids[k] : '\0';
      const auto uid = static_cast<unsigned char>(unit_id);
      double scale = fc.scale;
      if (!fc.legacy && !IsText(fc.kind) && mult_id != '\0') {
        const double m = EffectiveMultiplier(framing, mult_id);
        if (std::isfinite(m) && m != 0.0) scale = m;
      }
      std::string unit;
      if (unit_id != '\0') {
        if (framing.has_unit_label[uid]) {
          unit = framing.unit_labels[uid];
        } else if (const char* standard = StandardUnitLabel(unit_id)) {
          unit = standard;
        } else {
          unit = std::string(1, unit_id);
        }
      } else if (!def.has_fmtu && label == "TimeUS") {
        unit = "us";
      } else if (!def.has_fmtu && label == "TimeMS") {
        unit = "ms";
      }
      const auto column = static_cast<std::uint16_t>(def.column_names.size());
      const int op_index = static_cast<int>(def.ops.size());
      def.ops.push_back({fc.kind, offset, column, scale});
      if (fc.kind == FieldKind::kI16Array32) {
        for (int j = 0; j < 32; ++j) {
          def.column_names.push_back(label + "[" + std::to_string(j) + "]");
          def.column_units.push_back(unit);
          def.column_is_text.push_back(false);
        }
      } else {
        def.column_names.push_back(label);
        def.column_units.push_back(unit);
        def.column_is_text.push_back(IsText(fc.kind));
      }
      if (IsInteger(fc.kind) && fc.kind != FieldKind::kI16Array32) {
        const bool time_label =
            legacy_gps ? label == "T" : (label == "TimeUS" || label == "TimeMS");
        if (def.time_field < 0 && time_label) {
          def.time_field = op_index;
          def.time_scale = label == "TimeUS" ? 1e-6 : 1e-3;
        }
        const bool instance = def.has_fmtu ? unit_id == '#' : (label == "I" || label == "Instance");
        if (options.split_instances && def.instance_field < 0 && instance && !fc.legacy) {
          def.instance_field = op_index;
        }
      }
      offset = static_cast<std::uint16_t>(offset + fc.size);
    }
  }
}

namespace {

double ReadRaw(FieldKind kind, const std::uint8_t* q) {
  switch (kind) {
    case FieldKind::kI8:
      return static_cast<std::int8_t>(*q);
    case FieldKind::kU8:
      return *q;
    case FieldKind::kI16:
      return LoadLe<std::int16_t>(q);
    case FieldKind::kU16:
      return LoadLe<std::uint16_t>(q);
    case FieldKind::kI32:
      return LoadLe<std::int32_t>(q);
    case FieldKind::kU32:
      return LoadLe<std::uint32_t>(q);
    case FieldKind::kI64:
      return static_cast<double>(LoadLe<std::int64_t>(q));
    case FieldKind::kU64:
      return static_cast<double>(LoadLe<std::uint64_t>(q));
    case FieldKind::kF32:
      return LoadLe<float>(q);
    case FieldKind::kF64:
      return LoadLe<double>(q);
    case FieldKind::kF16:
      return HalfToDouble(LoadLe<std::uint16_t>(q));
    default:
      return std::numeric_limits<double>::quiet_NaN();
  }
}

struct Slot {
  std::uint32_t def = 0;
  int instance = -1;
  std::size_t rows = 0;
  std::size_t next = 0;
  std::vector<double*> numeric;     // per column (nullptr for text)
  std::vector<std::string*> texts;  // per column (nullptr for numeric)
  double* time = nullptr;
};

// Replaces each record's definition index by its slot index; counts the rows of every slot.
std::vector<Slot> AssignSlots(Framing& framing, const std::uint8_t* data) {
  std::vector<Slot> slots;
  struct PerDef {
    int plain = -1;
    std::vector<int> small;  // instance 0..255
    std::map<long long, int> other;
  };
  std::vector<PerDef> per_def(framing.defs.size());
  const auto new_slot = [&](std::uint32_t def, int instance) {
    slots.push_back(Slot{def, instance, 0, 0, {}, {}, nullptr});
    return static_cast<int>(slots.size() - 1);
  };
  for (RecordRef& record : framing.records) {
    const Definition& def = framing.defs[record.index];
    PerDef& lookup = per_def[record.index];
    int slot;
    if (def.instance_field < 0) {
      if (lookup.plain < 0) lookup.plain = new_slot(record.index, -1);
      slot = lookup.plain;
    } else {
      const FieldOp& op = def.ops[def.instance_field];
      const double raw = ReadRaw(op.kind, data + record.offset + 3 + op.offset);
      // raw is an integer value; beyond +-2^62 (never a real instance) it is clamped first.
      const auto value = static_cast<long long>(std::clamp(raw, -4.6e18, 4.6e18));
      if (value >= 0 && value < 256) {
        if (lookup.small.empty()) lookup.small.assign(256, -1);
        int& entry = lookup.small[static_cast<std::size_t>(value)];
        if (entry < 0) entry = new_slot(record.index, static_cast<int>(value));
        slot = entry;
      } else {
        auto [it, inserted] = lookup.other.try_emplace(value, -1);
        if (inserted) {
          const int instance =
              value > std::numeric_limits<int>::max()   ? std::numeric_limits<int>::max()
              : value < std::numeric_limits<int>::min() ? std::numeric_limits<int>::min()
                                                        : static_cast<int>(value);
          it->second = new_slot(record.index, instance);
        }
        slot = it->second;
      }
    }
    record.index = static_cast<std::uint32_t>(slot);
    ++slots[static_cast<std::size_t>(slot)].rows;
  }
  return slots;
}

void DecodeRecords(const Framing& framing, const std::uint8_t* data, std::vector<Slot>& slots) {
  for (const RecordRef& record : framing.records) {
    Slot& slot = slots[record.index];
    const Definition& def = framing.defs[slot.def];
    const std::size_t row = slot.next++;
    const std::uint8_t* payload = data + record.offset + 3;
    double* const* numeric = slot.numeric.data();
    for (const FieldOp& op : def.ops) {
      const std::uint8_t* q = payload + op.offset;
      double value = 0.0;
      switch (op.kind) {
        case FieldKind::kI8:
          value = static_cast<std::int8_t>(*q);
          break;
        case FieldKind::kU8:
          value = *q;
          break;
        case FieldKind::kI16:
          value = LoadLe<std::int16_t>(q);
          break;
        case FieldKind::kU16:
          value = LoadLe<std::uint16_t>(q);
          break;
        case FieldKind::kI32:
          value = LoadLe<std::int32_t>(q);
          break;
        case FieldKind::kU32:
          value = LoadLe<std::uint32_t>(q);
          break;
        case FieldKind::kI64:
          value = static_cast<double>(LoadLe<std::int64_t>(q));
          break;
        case FieldKind::kU64:
          value = static_cast<double>(LoadLe<std::uint64_t>(q));
          break;
        case FieldKind::kF32:
          value = LoadLe<float>(q);
          break;
        case FieldKind::kF64:
          value = LoadLe<double>(q);
          break;
        case FieldKind::kF16:
          value = HalfToDouble(LoadLe<std::uint16_t>(q));
          break;
        case FieldKind::kChar4:
        case FieldKind::kChar16:
        case FieldKind::kChar64:
          slot.texts[op.column][row] =
              SanitisedText(reinterpret_cast<const char*>(q), op.kind == FieldKind::kChar4    ? 4
                                                              : op.kind == FieldKind::kChar16 ? 16
                                                                                              : 64);
          continue;
        case FieldKind::kI16Array32:
          for (int j = 0; j < 32; ++j) {
            numeric[op.column + j][row] = LoadLe<std::int16_t>(q + 2 * j) * op.scale;
          }
          continue;
      }
      numeric[op.column][row] = value * op.scale;
    }
    if (def.time_field >= 0) {
      const FieldOp& op = def.ops[static_cast<std::size_t>(def.time_field)];
      slot.time[row] = ReadRaw(op.kind, payload + op.offset) * def.time_scale;
    }
  }
}

std::string FormatNumber(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.15g", value);
  return buffer;
}

void CollectSpecialMessages(logs::FlightLog& log) {
  for (const logs::LogMessage& message : log.messages) {
    if (message.name == "PARM") {
      const logs::LogColumn* name = message.Find("Name");
      const logs::LogColumn* value = message.Find("Value");
      if (name == nullptr || value == nullptr || !name->is_text || value->is_text) continue;
      for (std::size_t row = 0; row < message.rows(); ++row) {
        log.parameters[name->text[row]] = value->values[row];
      }
    } else if (message.name == "MSG") {
      const logs::LogColumn* text = message.Find("Message");
      if (text == nullptr || !text->is_text) continue;
      log.text_messages.insert(log.text_messages.end(), text->text.begin(), text->text.end());
    } else if (message.name == "VER" && message.rows() > 0) {
      for (const logs::LogColumn& column : message.columns) {
        log.info["VER." + column.name] =
            column.is_text ? column.text[0] : FormatNumber(column.values[0]);
        if (column.name == "FWS" && column.is_text && !column.text[0].empty()) {
          log.info["firmware"] = column.text[0];
        }
      }
    }
  }
  if (!log.info.contains("firmware")) {
    for (const std::string& text : log.text_messages) {
      if (text.starts_with("Ardu")) {
        log.info["firmware"] = text;
        break;
      }
    }
  }
}

}  // namespace
}  // namespace detail

Result<logs::FlightLog> ReadDataFlash(std::string_view bytes, const DataFlashReadOptions& options) {
  using namespace detail;
  if (Status valid = options.Validate(); !valid) return std::unexpected(valid.error());
  Result<Framing> framed = FrameLog(bytes, options);
  if (!framed) return std::unexpected(framed.error());
  Framing& framing = *framed;
  FinaliseDefinitions(framing, options);
  const auto* data = reinterpret_cast<const std::uint8_t*>(bytes.data());
  std::vector<Slot> slots = AssignSlots(framing, data);

  std::vector<logs::LogMessage> messages(slots.size());
  for (std::size_t s = 0; s < slots.size(); ++s) {
    Slot& slot = slots[s];
    const Definition& def = framing.defs[slot.def];
    logs::LogMessage& message = messages[s];
    message.name = def.name;
    message.instance = slot.instance;
    message.time_s.assign(slot.rows, std::numeric_limits<double>::quiet_NaN());
    slot.time = message.time_s.data();
    message.columns.resize(def.column_names.size());
    slot.numeric.assign(def.column_names.size(), nullptr);
    slot.texts.assign(def.column_names.size(), nullptr);
    for (std::size_t c = 0; c < def.column_names.size(); ++c) {
      logs::LogColumn& column = message.columns[c];
      column.name = def.column_names[c];
      column.unit = def.column_units[c];
      column.is_text = def.column_is_text[c];
      if (column.is_text) {
        column.text.resize(slot.rows);
        slot.texts[c] = column.text.data();
      } else {
        column.values.resize(slot.rows);
        slot.numeric[c] = column.values.data();
      }
    }
  }
  DecodeRecords(framing, data, slots);

  logs::FlightLog log;
  log.format = "dataflash";
  log.diagnostics = framing.diagnostics;
  // Sorted by (name, instance); slots of one name and instance keep their order of definition.
  std::vector<std::size_t> order(messages.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const logs::LogMessage& x = messages[a];
    const logs::LogMessage& y = messages[b];
    if (x.name != y.name) return x.name < y.name;
    return x.instance != y.instance ? x.instance < y.instance : a < b;
  });
  log.messages.reserve(messages.size());
  for (const std::size_t i : order) log.messages.push_back(std::move(messages[i]));
  CollectSpecialMessages(log);
  return log;
}

}  // namespace probecal::dataflash
