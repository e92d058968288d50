// Scanivalve DSA3217 wire protocol (REFERENCE section 7), as pure functions: ASCII command lines,
// the `SET <NAME> <VALUE>` lines that LIST answers with, binary scan packets 0x05/0x07/0x09, and a
// stream splitter that separates ASCII lines from binary packets on the one TCP stream and
// resynchronises on garbage. Used by the driver (dsa3217_scanner.hpp) and the simulator
// (dsa3217_device.hpp) alike, so both sides speak the same bytes. No I/O here.
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "probecal/core/error.hpp"

namespace probecal::traverse::dsa3217 {

inline constexpr int kChannels = 16;  // 16 sensors scanned sequentially
inline constexpr std::uint16_t kTcpPort = 23;
// UNVERIFIED (REFERENCE 7.2, 10.7): the manual does not state the byte order; working drivers on
// x86 read the packets as little-endian. Every multi-byte field below follows this constant.
inline constexpr std::endian kByteOrder = std::endian::little;
// Host -> device line terminator (drivers send LF or CR LF; we send CR LF).
inline constexpr std::string_view kCommandTerminator = "\r\n";

inline constexpr int kMinPeriodUs = 125;  // PERIOD: microseconds per channel
inline constexpr int kMaxPeriodUs = 65535;
inline constexpr int kMinAverage = 1;  // AVG: frames averaged by the module
inline constexpr int kMaxAverage = 240;

// Binary packet types (int16 at offset 0).
inline constexpr int kTypeRaw = 0x04;          // UNVERIFIED type code (REFERENCE 7.2); 72 bytes
inline constexpr int kTypeEu = 0x05;           // 104 bytes
inline constexpr int kTypeRawTime = 0x06;      // 80 bytes
inline constexpr int kTypeEuTime = 0x07;       // 112 bytes
inline constexpr int kTypeEuFloatTemp = 0x09;  // 136 bytes
inline constexpr int kTypePtp = 0x0A;          // variable; i32 size at offset 4
// UNVERIFIED: REFERENCE 7.1 gives the STATUS packet's layout (180 bytes) but not its type code.
inline constexpr int kTypeStatus = 0x08;

inline constexpr std::size_t kRawPacketSize = 72;
inline constexpr std::size_t kEuPacketSize = 104;
inline constexpr std::size_t kRawTimePacketSize = 80;
inline constexpr std::size_t kEuTimePacketSize = 112;
inline constexpr std::size_t kEuFloatTempPacketSize = 136;
inline constexpr std::size_t kStatusPacketSize = 180;
inline constexpr std::size_t kStatusTextOffset = 80;  // 20 bytes of status text
inline constexpr std::size_t kStatusTextSize = 20;

// Time unit field of 0x07 packets (and `SET TIME`).
inline constexpr int kTimeUnitUs = 1;
inline constexpr int kTimeUnitMs = 2;

// Packet size for a fixed-size type, 0 for an unknown or variable-size type.
[[nodiscard]] std::size_t PacketSize(int type);

// ---- timing ---------------------------------------------------------------------------------
[[nodiscard]] Status ValidatePeriod(int period_us);
[[nodiscard]] Status ValidateAverage(int average);
// 16 x PERIOD x AVG microseconds.
[[nodiscard]] constexpr std::int64_t FrameIntervalUs(int period_us, int average) {
  return std::int64_t{kChannels} * period_us * average;
}
[[nodiscard]] constexpr double FrameRateHz(int period_us, int average) {
  return 1e6 / static_cast<double>(FrameIntervalUs(period_us, average));
}

struct Timing {
  int period_us = 500;
  int average = 1;
  [[nodiscard]] double rate_hz() const { return FrameRateHz(period_us, average); }
};

// PERIOD and AVG for a requested frame rate. AVG starts at `min_average` (ScanConfig::averaging)
// and PERIOD = round(1e6 / (16 AVG rate)); when that PERIOD exceeds 65535 (rates below about
// 0.95/AVG Hz) AVG is raised to the smallest value that brings PERIOD into range. Rates above
// 1e6/(16 x 125 x AVG) = 500/AVG Hz are refused (kInvalidArgument). The exact rate of the
// result is 1e6 / (16 PERIOD AVG); it is within 0.4 % of the request.
[[nodiscard]] Result<Timing> ChooseTiming(double rate_hz, int min_average);

// ---- commands and settings --------------------------------------------------------------------
enum class Verb { kSet, kScan, kStop, kCalz, kList, kVersion, kStatus, kClear, kError, kSave };

struct Command {
  Command() = default;
  explicit Command(Verb v, std::string n = {}, std::string val = {})
      : verb(v), name(std::move(n)), value(std::move(val)) {}
  Verb verb = Verb::kStatus;
  std::string name;   // SET: parameter name (upper case); LIST: group ("S", "I", ...)
  std::string value;  // SET: value text
  friend bool operator==(const Command&, const Command&) = default;
};

// "SET PERIOD 125\r\n", "SCAN\r\n", "LIST S\r\n".
[[nodiscard]] std::string FormatCommand(const Command& command);
[[nodiscard]] std::string FormatSet(std::string_view name, std::string_view value);
[[nodiscard]] std::string FormatSet(std::string_view name, int value);
// One line without its terminator (case-insensitive verbs and names, any spacing).
[[nodiscard]] Result<Command> ParseCommand(std::string_view line);

// The scan-setting values this code base knows, checked as the device would (EU 0..2, AVG, PERIOD,
// FPS >= 0, BIN 0/1, TIME 0..3, UNITSCAN one of kUnits, XSCANTRIG 0/1). Unknown names pass.
[[nodiscard]] Status ValidateSetting(std::string_view name, std::string_view value);
[[nodiscard]] bool IsValidUnit(std::string_view unit);
inline constexpr std::array<std::string_view, 26> kUnits = {
    "ATM",  "BAR",   "CMHG",  "CMH2O",  "DECIBAR", "FTH2O", "GCM2", "INHG", "INH2O",
    "KPA",  "KGCM2", "KGM2",  "KIPIN2", "KNM2",    "MH2O",  "MMHG", "MPA",  "NCM2",
    "MBAR", "OZFT2", "OZIN2", "PA",     "PSF",     "NM2",   "PSI",  "TORR"};

// A reply line of LIST: "SET <NAME> <VALUE>" (the value may contain spaces).
struct Setting {
  std::string name;
  std::string value;
  friend bool operator==(const Setting&, const Setting&) = default;
};
[[nodiscard]] std::string FormatSettingLine(const Setting& setting);  // with CR LF
[[nodiscard]] Result<Setting> ParseSettingLine(std::string_view line);

// ---- binary scan packets ----------------------------------------------------------------------
struct Frame {
  int type = kTypeEuTime;                   // kTypeEu, kTypeEuTime or kTypeEuFloatTemp
  std::uint32_t frame_number = 0;           // the module's frame counter (i32 on the wire)
  std::array<float, kChannels> pressure{};  // in the UNITSCAN unit
  std::array<std::int16_t, kChannels> temperature_raw{};  // 0x05/0x07; scaling UNVERIFIED
  std::array<float, kChannels> temperature{};             // 0x09 only
  std::uint32_t time = 0;  // 0x07: time field (i32 on the wire), in `time_unit`
  int time_unit = 0;       // 0x07: kTimeUnitUs or kTimeUnitMs; 0 when the packet has no time

  [[nodiscard]] std::optional<double> time_s() const;  // time field in seconds, if any
};

[[nodiscard]] std::vector<std::uint8_t> EncodeFrame(const Frame& frame);
// Decodes one complete packet of type 0x05, 0x07 or 0x09 (size must match the type).
[[nodiscard]] Result<Frame> DecodeFrame(std::span<const std::uint8_t> packet);

// STATUS reply: 180 bytes, text at 80..99 (NUL or space padded).
[[nodiscard]] std::vector<std::uint8_t> EncodeStatusPacket(std::string_view text);
[[nodiscard]] Result<std::string> DecodeStatusPacket(std::span<const std::uint8_t> packet);

// ---- stream splitter --------------------------------------------------------------------------
struct Packet {
  enum class Kind { kLine, kBinary, kGarbage };
  Kind kind = Kind::kLine;
  std::int64_t offset = 0;          // stream offset of the first byte
  std::string line;                 // kLine: text without terminator
  int type = 0;                     // kBinary: packet type
  std::vector<std::uint8_t> bytes;  // kBinary: the whole packet; kGarbage: the bytes skipped
  Error error;                      // kGarbage: what was skipped, with `offset`
};

// Splits the device->host byte stream. A packet whose first byte is 0x01..0x1F followed by 0x00
// is binary (int16 LE type; ASCII packets never start with a control byte); a printable byte
// starts an ASCII line ending in CR, LF, CR LF or LF CR. Anything else - an unknown type, a
// control byte inside a line, a line longer than `max_line`, an implausible 0x07 time unit - is
// garbage: skipped up to the next plausible packet start and reported once per run as a kParse
// Error whose offset is the stream offset of its first byte.
class StreamSplitter {
 public:
  StreamSplitter() = default;
  explicit StreamSplitter(std::size_t max_line) : max_line_(max_line) {}
  void Append(std::span<const std::uint8_t> bytes);
  // The next complete packet, or nullopt when more bytes are needed.
  [[nodiscard]] std::optional<Packet> Next();
  // Drops buffered bytes (offsets keep counting).
  void Clear();
  [[nodiscard]] std::size_t buffered() const { return buffer_.size() - start_; }
  [[nodiscard]] std::int64_t offset() const { return consumed_; }

 private:
  enum class Start { kNeedMore, kLine, kBinary, kTerminator, kGarbage };
  [[nodiscard]] Start Classify(std::size_t at, std::size_t* length) const;
  void Consume(std::size_t n);

  std::size_t max_line_ = 512;
  std::vector<std::uint8_t> buffer_;
  std::size_t start_ = 0;      // first unconsumed byte in buffer_
  std::int64_t consumed_ = 0;  // stream offset of buffer_[start_]
};

}  // namespace probecal::traverse::dsa3217
