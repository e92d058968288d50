// Pass 1 of the DataFlash reader: find the record boundaries (with resynchronisation), build the
// definitions from FMT records and collect FMTU, UNIT and MULT.
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>

#include "reader_internal.hpp"

namespace probecal::dataflash::detail {
namespace {

Definition BootstrapFmt() {
  Definition def;
  def.type = kFmtType;
  def.length = kFmtLength;
  def.name = "FMT";
  def.format = "BBnNZ";
  def.labels = {"Type", "Length", "Name", "Format", "Columns"};  // by position (REFERENCE 1.2)
  return def;
}

std::vector<std::string> SplitLabels(const std::string& columns, std::size_t fields) {
  std::vector<std::string> labels;
  std::size_t start = 0;
  while (labels.size() < fields && start <= columns.size() && !columns.empty()) {
    const std::size_t comma = columns.find(',', start);
    const std::size_t end = comma == std::string::npos ? columns.size() : comma;
    labels.push_back(columns.substr(start, end - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  for (std::size_t k = 0; k < labels.size(); ++k) {
    if (labels[k].empty()) labels[k] = "F" + std::to_string(k);
  }
  while (labels.size() < fields) labels.push_back("F" + std::to_string(labels.size()));
  return labels;
}

// Parses one FMT payload. nullopt: corrupt; a Definition with name "" : valid but no change.
std::optional<Definition> ParseFmt(const std::uint8_t* p) {
  Definition def;
  def.type = p[0];
  def.length = p[1];
  def.name = SanitisedText(reinterpret_cast<const char*>(p + 2), 4);
  def.format = SanitisedText(reinterpret_cast<const char*>(p + 6), 16);
  if (def.type == kFmtType) {
    // The log's own FMT-for-FMT: must agree with the bootstrap; its labels are not used.
    if (def.length != kFmtLength || def.format != "BBnNZ") return std::nullopt;
    def.name.clear();
    return def;
  }
  if (def.name.empty() || def.format.empty() || def.length < 3) return std::nullopt;
  std::size_t size = 3;
  for (const char c : def.format) {
    const FormatChar* fc = LookupFormatChar(c);
    if (fc == nullptr) return std::nullopt;
    size += fc->size;
  }
  if (size != def.length) return std::nullopt;
  def.labels =
      SplitLabels(SanitisedText(reinterpret_cast<const char*>(p + 22), 64), def.format.size());
  return def;
}

struct PendingFmtu {
  bool present = false;
  std::string units, mults;
};

class Framer {
 public:
  Framer(std::string_view bytes, const DataFlashReadOptions& options)
      : data_(reinterpret_cast<const std::uint8_t*>(bytes.data())),
        size_(bytes.size()),
        options_(options) {
    current_.fill(-1);
    framing_.defs.push_back(BootstrapFmt());
    current_[kFmtType] = 0;
    framing_.diagnostics.bytes = size_;
  }

  Result<Framing> Run() {
    if (size_ == 0) {
      return std::unexpected(
          Error{ErrorCode::kParse, "not a DataFlash log: empty input", {}, 0, 0});
    }
    if (size_ > std::numeric_limits<std::uint32_t>::max()) {
      return MakeError(ErrorCode::kUnsupported, "DataFlash log larger than 4 GiB");
    }
    framing_.records.reserve(size_ / 32);
    std::size_t pos = 0;
    bool in_sync = true;
    auto& diag = framing_.diagnostics;
    while (pos < size_) {
      if (!found_fmt_ && pos >= options_.header_search_bytes) break;
      const std::size_t left = size_ - pos;
      if (left >= 3 && data_[pos] == kHead1 && data_[pos + 1] == kHead2) {
        const int index = current_[data_[pos + 2]];
        if (index >= 0) {
          const std::size_t length = framing_.defs[index].length;
          if (length > left) {
            diag.truncated_tail = left;
            pos = size_;
            break;
          }
          if (Accept(static_cast<std::size_t>(index), pos)) {
            pos += length;
            in_sync = true;
            continue;
          }
        } else {
          ++diag.unknown_records;
        }
      } else if (left < 3 && data_[pos] == kHead1 && (left == 1 || data_[pos + 1] == kHead2)) {
        diag.truncated_tail = left;
        break;
      }
      if (in_sync) {
        ++diag.resync_events;
        in_sync = false;
      }
      const std::size_t from = pos + 1;
      const void* next = from < size_ ? std::memchr(data_ + from, kHead1, size_ - from) : nullptr;
      const std::size_t to =
          next ? static_cast<std::size_t>(static_cast<const std::uint8_t*>(next) - data_) : size_;
      diag.skipped_bytes += to - pos;
      pos = to;
    }
    if (!found_fmt_) {
      return std::unexpected(
          Error{ErrorCode::kParse,
                "not a DataFlash log: no FMT record in the first " +
                    std::to_string(std::min(size_, options_.header_search_bytes)) + " bytes",
                {},
                0,
                0});
    }
    return std::move(framing_);
  }

 private:
  // Handles one framed record; false when it is a corrupt FMT (then treated as garbage).
  bool Accept(std::size_t index, std::size_t pos) {
    const std::uint8_t* payload = data_ + pos + 3;
    if (index == 0) {
      std::optional<Definition> def = ParseFmt(payload);
      if (!def) return false;
      if (pos < options_.header_search_bytes) found_fmt_ = true;
      if (!def->name.empty()) Define(std::move(*def));
    } else if (static_cast<int>(index) == fmtu_def_) {
      ApplyFmtu(payload);
    } else if (static_cast<int>(index) == unit_def_) {
      const auto id = payload[8];
      framing_.unit_labels[id] = SanitisedText(reinterpret_cast<const char*>(payload + 9), 64);
      framing_.has_unit_label[id] = true;
    } else if (static_cast<int>(index) == mult_def_) {
      const auto id = payload[8];
      framing_.multipliers[id] = LoadLe<double>(payload + 9);
      framing_.has_multiplier[id] = true;
    }
    framing_.records.push_back(
        {static_cast<std::uint32_t>(pos), static_cast<std::uint32_t>(index)});
    return true;
  }

  void Define(Definition def) {
    const int existing = current_[def.type];
    if (existing > 0) {
      const Definition& old = framing_.defs[existing];
      if (old.name == def.name && old.format == def.format && old.labels == def.labels) return;
    }
    const int index = static_cast<int>(framing_.defs.size());
    const std::uint8_t type = def.type;
    if (def.name == "FMTU" && def.format == "QBNN") fmtu_def_ = index;
    if (def.name == "UNIT" && def.format == "QbZ") unit_def_ = index;
    if (def.name == "MULT" && def.format == "Qbd") mult_def_ = index;
    framing_.defs.push_back(std::move(def));
    current_[type] = index;
    PendingFmtu& pending = pending_[type];
    if (pending.present) {
      SetFmtu(framing_.defs.back(), pending.units, pending.mults);
      pending.present = false;
    }
  }

  static void SetFmtu(Definition& def, std::string units, std::string mults) {
    def.unit_ids = std::move(units);
    def.mult_ids = std::move(mults);
    def.has_fmtu = true;
  }

  void ApplyFmtu(const std::uint8_t* payload) {
    const std::uint8_t type = payload[8];
    std::string units = SanitisedText(reinterpret_cast<const char*>(payload + 9), 16);
    std::string mults = SanitisedText(reinterpret_cast<const char*>(payload + 25), 16);
    const int index = current_[type];
    if (index > 0) {
      SetFmtu(framing_.defs[index], std::move(units), std::move(mults));
    } else if (type != kFmtType) {
      pending_[type] = {true, std::move(units), std::move(mults)};
    }
  }

  const std::uint8_t* data_;
  std::size_t size_;
  const DataFlashReadOptions& options_;
  Framing framing_;
  std::array<int, 256> current_{};
  std::array<PendingFmtu, 256> pending_{};
  int fmtu_def_ = -1, unit_def_ = -1, mult_def_ = -1;
  bool found_fmt_ = false;
};

}  // namespace

Result<Framing> FrameLog(std::string_view bytes, const DataFlashReadOptions& options) {
  return Framer(bytes, options).Run();
}

}  // namespace probecal::dataflash::detail
