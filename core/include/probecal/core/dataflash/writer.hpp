// ArduPilot DataFlash writer: define message types, append rows, get the bytes. The writer emits
// the FMT record of every type it defines and, unless disabled, UNIT and MULT tables and an FMTU
// record per type, so ReadDataFlash (and pymavlink / Mission Planner) can decode the log.
//
// Append takes values as ReadDataFlash returns them: legacy characters in their scaled unit
// (c: centi-units given as units, L: degrees), plain fields divided by their FMTU multiplier
// (TimeUS with mult F given in seconds); integers are rounded to nearest. Values outside a field's
// range (or NaN for an integer field) are an error naming the field.
//
// EncodeAutopilotDataFlash writes an ArduPlane-4.2.3-like log of an AutopilotSeries: VER, MSG,
// ATT QccccCCCCB (or the 4.7 float layout QffffffB), GPS QBBIHBcLLeffffB (GMS/GWk from utc_s;
// GWk 0 where utc_s is NaN), ARSP QBffcffBBfB, BARO QBffcfIffB, records in time order.
#pragma once

#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "probecal/core/error.hpp"
#include "probecal/core/flight/streams.hpp"

namespace probecal::dataflash {

struct DataFlashMessageSpec {
  std::string name;                  // 1-4 printable characters
  std::string format;                // 1-16 format characters (REFERENCE 1.3)
  std::vector<std::string> columns;  // one label per field; joined with ',' at most 64 chars
  std::string units;                 // one UNIT id per field, or empty (then no FMTU for this type)
  std::string multipliers;           // one MULT id per field (same length as units)
};

struct DataFlashWriterOptions {
  bool write_units = true;  // false: no UNIT/MULT/FMTU at all, as a 3.x log
};

class DataFlashWriter {
 public:
  explicit DataFlashWriter(DataFlashWriterOptions options = {});

  // Assigns the next free type id and writes the FMT (and FMTU) record.
  Status Define(const DataFlashMessageSpec& spec);

  // One record of `name`: `values` holds one value per numeric field element ('a' takes 32),
  // `texts` one string per text field (n N Z), both in field order.
  Status Append(std::string_view name, std::span<const double> values,
                std::span<const std::string> texts = {});

  [[nodiscard]] const std::string& bytes() const { return bytes_; }

 private:
  struct Type {
    std::uint8_t id = 0;
    std::string format;
    std::string columns_csv;
    std::vector<double> scales;  // per field
  };
  void WriteFmt(std::uint8_t id, std::size_t length, std::string_view name, std::string_view format,
                std::string_view columns);

  DataFlashWriterOptions options_;
  std::string bytes_;
  std::map<std::string, Type, std::less<>> types_;
  int next_id_ = 1;
};

struct DataFlashWriteOptions {
  bool float_attitude = false;  // ATT as 4.7 QffffffB (float degrees) instead of centidegrees
  std::string firmware = "ArduPlane V4.2.3 (probecal synthetic)";  // VER FWS and the first MSG

  [[nodiscard]] Status Validate() const;  // firmware: at most 64 printable ASCII characters
};

// Rows beyond the shortest vector of a stream are ignored; values are clamped to their field's
// range (yaw and course wrapped to [0, 360)). Invalid options (see Validate) fall back to the
// defaults of the offending member.
std::string EncodeAutopilotDataFlash(const flight::AutopilotSeries& series,
                                     const DataFlashWriteOptions& options);

}  // namespace probecal::dataflash
