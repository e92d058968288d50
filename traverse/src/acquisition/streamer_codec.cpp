// Serial streamer frames, stream decoder and ASCII commands (see streamer_codec.hpp and
// docs/serial-streamer.md).
#include "probecal/traverse/streamer_codec.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>

#include "byte_order.hpp"

namespace probecal::traverse::streamer {
namespace {

using namespace acquisition_detail;  // NOLINT(google-build-using-namespace)
constexpr auto kLe = std::endian::little;

bool IsPrintable(std::uint8_t b) { return b >= 0x20 && b < 0x7F; }

bool ValidType(std::uint8_t t) { return t >= 1 && t <= 3; }

std::string_view Trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

std::string Upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

template <class T>
std::optional<T> ParseNumber(std::string_view s) {
  T v{};
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

}  // namespace

ScanQuantity QuantityOf(PayloadType type) {
  switch (type) {
    case PayloadType::kPascalF32:
      return ScanQuantity::kPressurePa;
    case PayloadType::kVoltsF32:
      return ScanQuantity::kVolts;
    case PayloadType::kCountsI32:
      return ScanQuantity::kCounts;
  }
  return ScanQuantity::kCounts;
}

std::uint16_t Crc16Xmodem(std::span<const std::uint8_t> bytes, std::uint16_t crc) {
  for (std::uint8_t b : bytes) {
    crc = static_cast<std::uint16_t>(crc ^ (static_cast<std::uint16_t>(b) << 8));
    for (int i = 0; i < 8; ++i) {
      crc = (crc & 0x8000U) != 0 ? static_cast<std::uint16_t>((crc << 1) ^ 0x1021U)
                                 : static_cast<std::uint16_t>(crc << 1);
    }
  }
  return crc;
}

std::vector<std::uint8_t> EncodeFrame(const Frame& frame) {
  std::vector<std::uint8_t> out;
  out.reserve(FrameSize(static_cast<int>(frame.values.size())));
  out.push_back(kSync0);
  out.push_back(kSync1);
  out.push_back(kVersion);
  out.push_back(static_cast<std::uint8_t>(frame.type));
  out.push_back(static_cast<std::uint8_t>(frame.values.size()));
  PutU32<kLe>(out, frame.sequence);
  PutU64<kLe>(out, frame.time_us);
  for (double v : frame.values) {
    if (frame.type == PayloadType::kCountsI32) {
      constexpr double lo = std::numeric_limits<std::int32_t>::min();
      constexpr double hi = std::numeric_limits<std::int32_t>::max();
      const double r = std::isnan(v) ? 0.0 : std::clamp(std::round(v), lo, hi);
      PutU32<kLe>(out, static_cast<std::uint32_t>(static_cast<std::int32_t>(r)));
    } else {
      PutF32<kLe>(out, static_cast<float>(v));
    }
  }
  const std::uint16_t crc = Crc16Xmodem(std::span(out).subspan(2));
  PutU16<kLe>(out, crc);
  return out;
}

Result<Frame> DecodeFrame(std::span<const std::uint8_t> bytes) {
  auto fail = [](std::string m) { return MakeError(ErrorCode::kParse, "streamer: " + m); };
  if (bytes.size() < kHeaderSize + kCrcSize) return fail("frame shorter than its header");
  if (bytes[0] != kSync0 || bytes[1] != kSync1) return fail("no sync word A5 5A");
  if (bytes[2] != kVersion) return fail("protocol version " + std::to_string(bytes[2]));
  if (!ValidType(bytes[3])) return fail("payload type " + std::to_string(bytes[3]));
  const int n = bytes[4];
  if (n < 1 || n > kMaxChannels) return fail("channel count " + std::to_string(n));
  if (bytes.size() != FrameSize(n)) {
    return fail("frame of " + std::to_string(bytes.size()) + " bytes, expected " +
                std::to_string(FrameSize(n)));
  }
  const std::size_t crc_at = bytes.size() - kCrcSize;
  const std::uint16_t crc = Crc16Xmodem(bytes.subspan(2, crc_at - 2));
  const std::uint16_t sent = GetU16<kLe>(bytes, crc_at);
  if (crc != sent) {
    return fail("CRC " + std::to_string(sent) + " sent, " + std::to_string(crc) + " computed");
  }
  Frame frame;
  frame.type = static_cast<PayloadType>(bytes[3]);
  frame.sequence = GetU32<kLe>(bytes, 5);
  frame.time_us = GetU64<kLe>(bytes, 9);
  frame.values.resize(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < frame.values.size(); ++i) {
    const std::size_t at = kHeaderSize + 4 * i;
    frame.values[i] = frame.type == PayloadType::kCountsI32
                          ? static_cast<double>(static_cast<std::int32_t>(GetU32<kLe>(bytes, at)))
                          : static_cast<double>(GetF32<kLe>(bytes, at));
  }
  return frame;
}

void StreamDecoder::Append(std::span<const std::uint8_t> bytes) {
  if (start_ > 0 && start_ >= buffer_.size() / 2) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start_));
    start_ = 0;
  }
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
}

void StreamDecoder::Clear() {
  consumed_ += static_cast<std::int64_t>(buffer_.size() - start_);
  buffer_.clear();
  start_ = 0;
}

void StreamDecoder::Consume(std::size_t n) {
  start_ += n;
  consumed_ += static_cast<std::int64_t>(n);
  if (start_ == buffer_.size()) {
    buffer_.clear();
    start_ = 0;
  }
}

StreamDecoder::Start StreamDecoder::Classify(std::size_t at, std::size_t* length) const {
  const std::span<const std::uint8_t> buf(buffer_);
  const std::size_t avail = buf.size() - at;
  const std::uint8_t b0 = buf[at];
  if (b0 == kSync0) {
    if (avail < 2) return Start::kNeedMore;
    if (buf[at + 1] != kSync1) return Start::kGarbage;
    if (avail < kHeaderSize) return Start::kNeedMore;
    const int n = buf[at + 4];
    if (buf[at + 2] != kVersion || !ValidType(buf[at + 3]) || n < 1 || n > kMaxChannels) {
      return Start::kBadHeader;
    }
    const std::size_t size = FrameSize(n);
    if (avail < size) return Start::kNeedMore;
    const std::uint16_t crc = Crc16Xmodem(buf.subspan(at + 2, size - 2 - kCrcSize));
    if (crc != GetU16<kLe>(buf, at + size - kCrcSize)) return Start::kBadCrc;
    *length = size;
    return Start::kFrame;
  }
  if (b0 == '\r' || b0 == '\n') {
    *length = 1;
    return Start::kTerminator;
  }
  if (!IsPrintable(b0)) return Start::kGarbage;
  for (std::size_t i = 0; i < avail && i <= kMaxLine; ++i) {
    const std::uint8_t b = buf[at + i];
    if (b == '\r' || b == '\n') {
      *length = i;
      return Start::kLine;
    }
    if (!IsPrintable(b) && b != '\t') return Start::kGarbage;
  }
  return avail > kMaxLine ? Start::kGarbage : Start::kNeedMore;
}

std::optional<Event> StreamDecoder::Next() {
  std::size_t garbage = 0;
  auto error_event = [&](std::size_t skip, std::string message) {
    Event e;
    e.kind = Event::Kind::kError;
    e.offset = consumed_;
    e.error = Error{ErrorCode::kParse, "streamer: " + std::move(message), {}, 0, consumed_};
    Consume(skip);
    return e;
  };
  while (start_ + garbage < buffer_.size()) {
    std::size_t length = 0;
    const Start kind = Classify(start_ + garbage, &length);
    if (kind == Start::kGarbage) {
      ++garbage;
      continue;
    }
    if (garbage > 0) {
      garbage_bytes_ += garbage;
      return error_event(garbage, "skipped " + std::to_string(garbage) +
                                      " bytes that are neither a frame nor a reply line");
    }
    switch (kind) {
      case Start::kNeedMore:
        return std::nullopt;
      case Start::kTerminator:
        Consume(1);
        continue;
      case Start::kBadHeader:
        ++header_errors_;
        return error_event(1, "impossible frame header (version, payload type or channel count)");
      case Start::kBadCrc:
        ++crc_errors_;
        return error_event(1, "frame with a bad CRC dropped");
      case Start::kLine: {
        Event e;
        e.kind = Event::Kind::kLine;
        e.offset = consumed_;
        e.line.assign(buffer_.begin() + static_cast<std::ptrdiff_t>(start_),
                      buffer_.begin() + static_cast<std::ptrdiff_t>(start_ + length));
        Consume(length + 1);
        return e;
      }
      case Start::kFrame: {
        Event e;
        e.kind = Event::Kind::kFrame;
        e.offset = consumed_;
        auto frame = DecodeFrame(std::span(buffer_).subspan(start_, length));
        Consume(length);
        if (!frame) {  // cannot happen after Classify; kept as a guard
          e.kind = Event::Kind::kError;
          e.error = frame.error();
          e.error.offset = e.offset;
          return e;
        }
        e.frame = std::move(*frame);
        return e;
      }
      case Start::kGarbage:
        break;
    }
  }
  if (garbage > 0) {
    garbage_bytes_ += garbage;
    return error_event(garbage, "skipped " + std::to_string(garbage) +
                                    " bytes that are neither a frame nor a reply line");
  }
  return std::nullopt;
}

std::string FormatNumber(double value) {
  std::array<char, 32> buf{};
  const auto [ptr, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), value);
  return ec == std::errc() ? std::string(buf.data(), ptr) : std::string("nan");
}

std::string FormatCommand(const Command& command) {
  switch (command.verb) {
    case Verb::kIdQuery:
      return "ID?\n";
    case Verb::kRate:
      return "RATE " + FormatNumber(command.rate_hz) + "\n";
    case Verb::kChannels: {
      std::string out = "CHANNELS ";
      for (std::size_t i = 0; i < command.channels.size(); ++i) {
        if (i > 0) out += ",";
        out += std::to_string(command.channels[i]);
      }
      return out + "\n";
    }
    case Verb::kStart:
      return "START\n";
    case Verb::kStop:
      return "STOP\n";
  }
  return "\n";
}

Result<Command> ParseCommand(std::string_view line) {
  line = Trim(line);
  const std::size_t space = line.find(' ');
  const std::string verb = Upper(line.substr(0, space));
  const std::string_view arg = space == std::string_view::npos ? "" : Trim(line.substr(space));
  auto fail = [&](std::string m) { return MakeError(ErrorCode::kParse, m); };
  if (verb == "ID?" || verb == "START" || verb == "STOP") {
    if (!arg.empty()) return fail(verb + " takes no argument");
    return Command(verb == "ID?" ? Verb::kIdQuery : (verb == "START" ? Verb::kStart : Verb::kStop));
  }
  if (verb == "RATE") {
    const auto hz = ParseNumber<double>(arg);
    if (!hz || !(*hz > 0.0) || !std::isfinite(*hz)) return fail("RATE needs a rate > 0 in Hz");
    return Command(Verb::kRate, *hz);
  }
  if (verb == "CHANNELS") {
    Command c(Verb::kChannels);
    std::string_view rest = arg;
    while (!rest.empty()) {
      const std::size_t comma = rest.find(',');
      const auto n = ParseNumber<int>(Trim(rest.substr(0, comma)));
      if (!n || *n < 0) return fail("CHANNELS needs channel numbers >= 0 separated by commas");
      c.channels.push_back(*n);
      rest = comma == std::string_view::npos ? std::string_view() : rest.substr(comma + 1);
    }
    if (c.channels.empty()) return fail("CHANNELS needs at least one channel");
    return c;
  }
  return fail("unknown command '" + std::string(line) + "'");
}

std::string FormatReply(const Reply& reply) {
  std::string out = reply.ok ? "OK" : "ERR";
  if (!reply.text.empty()) out += " " + reply.text;
  return out + "\n";
}

Result<Reply> ParseReply(std::string_view line) {
  line = Trim(line);
  if (line == "OK") return Reply{true, {}};
  if (line.starts_with("OK ")) return Reply{true, std::string(Trim(line.substr(3)))};
  if (line == "ERR") return Reply{false, {}};
  if (line.starts_with("ERR ")) return Reply{false, std::string(Trim(line.substr(4)))};
  return MakeError(ErrorCode::kParse,
                   "streamer: reply '" + std::string(line) + "' is neither OK nor ERR");
}

std::string FormatIdentity(const Identity& identity) {
  return "model=" + identity.model + " channels=" + std::to_string(identity.channels) +
         " max_rate_hz=" + FormatNumber(identity.max_rate_hz);
}

Result<Identity> ParseIdentity(std::string_view text) {
  Identity id;
  std::string_view rest = Trim(text);
  while (!rest.empty()) {
    const std::size_t space = rest.find(' ');
    const std::string_view token = rest.substr(0, space);
    rest = space == std::string_view::npos ? std::string_view() : Trim(rest.substr(space));
    const std::size_t eq = token.find('=');
    if (eq == std::string_view::npos) continue;
    const std::string_view key = token.substr(0, eq);
    const std::string_view value = token.substr(eq + 1);
    if (key == "model") id.model = std::string(value);
    if (key == "channels") id.channels = ParseNumber<int>(value).value_or(0);
    if (key == "max_rate_hz") id.max_rate_hz = ParseNumber<double>(value).value_or(0.0);
  }
  if (id.model.empty() || id.channels < 1 || id.channels > kMaxChannels ||
      !(id.max_rate_hz > 0.0)) {
    return MakeError(ErrorCode::kParse, "streamer: identity '" + std::string(text) +
                                            "' lacks model, channels (1..64) or max_rate_hz");
  }
  return id;
}

}  // namespace probecal::traverse::streamer
