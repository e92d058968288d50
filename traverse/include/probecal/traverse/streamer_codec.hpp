// The framed serial streamer protocol of our microcontroller DAQs (docs/serial-streamer.md), as
// pure functions: binary data frames (sync A5 5A, version, payload type, channel count, sequence
// number, device microseconds, values, CRC-16/XMODEM), a stream decoder that also picks out the
// ASCII reply lines travelling on the same line and resynchronises after bad bytes or a bad CRC,
// and the ASCII host commands with their OK / ERR replies. Used by StreamerScanner and the
// StreamerDevice simulator. No I/O here.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "probecal/core/error.hpp"
#include "probecal/traverse/pressure_scanner.hpp"

namespace probecal::traverse::streamer {

inline constexpr std::uint8_t kSync0 = 0xA5;
inline constexpr std::uint8_t kSync1 = 0x5A;
inline constexpr std::uint8_t kVersion = 1;
inline constexpr std::size_t kHeaderSize = 17;  // sync 2, version, type, N, seq 4, time 8
inline constexpr std::size_t kCrcSize = 2;
inline constexpr int kMaxChannels = 64;
inline constexpr std::size_t kMaxLine = 256;  // longest ASCII reply line

enum class PayloadType : std::uint8_t { kPascalF32 = 1, kVoltsF32 = 2, kCountsI32 = 3 };

[[nodiscard]] ScanQuantity QuantityOf(PayloadType type);
// 19 + 4 N bytes.
[[nodiscard]] constexpr std::size_t FrameSize(int channels) {
  return kHeaderSize + 4 * static_cast<std::size_t>(channels) + kCrcSize;
}

// CRC-16/XMODEM: polynomial 0x1021, initial 0, no reflection, no final XOR ("123456789" ->
// 0x31C3). `crc` continues a running value.
[[nodiscard]] std::uint16_t Crc16Xmodem(std::span<const std::uint8_t> bytes, std::uint16_t crc = 0);

struct Frame {
  PayloadType type = PayloadType::kPascalF32;
  std::uint32_t sequence = 0;
  std::uint64_t time_us = 0;   // device clock
  std::vector<double> values;  // f32 or i32 on the wire
};

// Encodes with a correct CRC; values are rounded to f32 or to the nearest i32 (clamped).
[[nodiscard]] std::vector<std::uint8_t> EncodeFrame(const Frame& frame);
// One complete frame (sync included); checks version, type, N, size and CRC.
[[nodiscard]] Result<Frame> DecodeFrame(std::span<const std::uint8_t> bytes);

struct Event {
  enum class Kind { kFrame, kLine, kError };
  Kind kind = Kind::kFrame;
  std::int64_t offset = 0;  // stream offset of the first byte
  Frame frame;              // kFrame
  std::string line;         // kLine: without CR / LF
  Error error;              // kError: bad CRC, bad header or garbage, with `offset`
};

// Splits the device->host stream into frames, ASCII lines (a printable first byte, up to LF;
// a CR before the LF is dropped) and errors. After a bad CRC or an impossible header the decoder
// skips the first sync byte and searches again, so one corrupted frame costs that frame only.
class StreamDecoder {
 public:
  void Append(std::span<const std::uint8_t> bytes);
  [[nodiscard]] std::optional<Event> Next();
  void Clear();
  [[nodiscard]] std::uint64_t crc_errors() const { return crc_errors_; }
  [[nodiscard]] std::uint64_t header_errors() const { return header_errors_; }
  [[nodiscard]] std::uint64_t garbage_bytes() const { return garbage_bytes_; }
  [[nodiscard]] std::int64_t offset() const { return consumed_; }

 private:
  enum class Start { kNeedMore, kFrame, kLine, kTerminator, kBadHeader, kBadCrc, kGarbage };
  [[nodiscard]] Start Classify(std::size_t at, std::size_t* length) const;
  void Consume(std::size_t n);

  std::vector<std::uint8_t> buffer_;
  std::size_t start_ = 0;
  std::int64_t consumed_ = 0;
  std::uint64_t crc_errors_ = 0;
  std::uint64_t header_errors_ = 0;
  std::uint64_t garbage_bytes_ = 0;
};

// ---- host commands (ASCII lines ending in LF) --------------------------------------------------
enum class Verb { kIdQuery, kRate, kChannels, kStart, kStop };

struct Command {
  Command() = default;
  explicit Command(Verb v, double rate = 0.0, std::vector<int> list = {})
      : verb(v), rate_hz(rate), channels(std::move(list)) {}
  Verb verb = Verb::kIdQuery;
  double rate_hz = 0.0;       // RATE
  std::vector<int> channels;  // CHANNELS (0-based, in frame order)
  friend bool operator==(const Command&, const Command&) = default;
};

// "ID?\n", "RATE 500\n", "CHANNELS 0,1,2\n", "START\n", "STOP\n".
[[nodiscard]] std::string FormatCommand(const Command& command);
[[nodiscard]] Result<Command> ParseCommand(std::string_view line);

// Every command has one reply line: "OK", "OK <data>" or "ERR <text>".
struct Reply {
  bool ok = true;
  std::string text;  // data after OK, or the error text
  friend bool operator==(const Reply&, const Reply&) = default;
};
[[nodiscard]] std::string FormatReply(const Reply& reply);
// kParse when the line is neither OK nor ERR.
[[nodiscard]] Result<Reply> ParseReply(std::string_view line);

// ID? data: "model=<word> channels=<N> max_rate_hz=<R>" (keys in any order, others ignored).
struct Identity {
  std::string model;
  int channels = 0;
  double max_rate_hz = 0.0;
  friend bool operator==(const Identity&, const Identity&) = default;
};
[[nodiscard]] std::string FormatIdentity(const Identity& identity);
[[nodiscard]] Result<Identity> ParseIdentity(std::string_view text);

// Shortest decimal text that reads back to the same double.
[[nodiscard]] std::string FormatNumber(double value);

}  // namespace probecal::traverse::streamer
