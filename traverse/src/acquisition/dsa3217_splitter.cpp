// DSA3217 stream splitter: ASCII lines vs binary packets vs garbage (see dsa3217_codec.hpp).
#include <algorithm>

#include "byte_order.hpp"
#include "probecal/traverse/dsa3217_codec.hpp"

namespace probecal::traverse::dsa3217 {
namespace {

using namespace acquisition_detail;  // NOLINT(google-build-using-namespace)

constexpr std::uint8_t kCr = 0x0D;
constexpr std::uint8_t kLf = 0x0A;
constexpr std::uint8_t kTab = 0x09;
constexpr std::int32_t kMaxPtpPacket = 4096;  // sanity bound for the size field of 0x0A packets

bool IsPrintable(std::uint8_t b) { return b >= 0x20 && b < 0x7F; }

}  // namespace

void StreamSplitter::Append(std::span<const std::uint8_t> bytes) {
  if (start_ > 0 && start_ >= buffer_.size() / 2) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start_));
    start_ = 0;
  }
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
}

void StreamSplitter::Clear() {
  consumed_ += static_cast<std::int64_t>(buffer_.size() - start_);
  buffer_.clear();
  start_ = 0;
}

void StreamSplitter::Consume(std::size_t n) {
  start_ += n;
  consumed_ += static_cast<std::int64_t>(n);
  if (start_ == buffer_.size()) {
    buffer_.clear();
    start_ = 0;
  }
}

StreamSplitter::Start StreamSplitter::Classify(std::size_t at, std::size_t* length) const {
  const std::span<const std::uint8_t> buf(buffer_);
  const std::size_t avail = buf.size() - at;
  const std::uint8_t b0 = buf[at];
  if (b0 == kCr || b0 == kLf) {
    // LF followed by 0x00 is the int32 type of a PTP packet (0x0A); otherwise a terminator.
    if (b0 == kLf && kByteOrder == std::endian::little) {
      if (avail < 2) return Start::kNeedMore;
      if (buf[at + 1] != 0) {
        *length = 1;
        return Start::kTerminator;
      }
    } else {
      *length = 1;
      return Start::kTerminator;
    }
  }
  if (avail < 2) return IsPrintable(b0) || b0 < 0x20 ? Start::kNeedMore : Start::kGarbage;
  const std::uint16_t type = GetU16<kByteOrder>(buf, at);
  if (type >= 0x01 && type <= 0x1F) {
    std::size_t size = PacketSize(type);
    if (type == kTypePtp) {
      if (avail < 8) return Start::kNeedMore;
      const auto declared = static_cast<std::int32_t>(GetU32<kByteOrder>(buf, at + 4));
      if (declared < 8 || declared > kMaxPtpPacket) return Start::kGarbage;
      size = static_cast<std::size_t>(declared);
    }
    if (size == 0) return Start::kGarbage;
    if (avail < size) return Start::kNeedMore;
    if (type == kTypeEuTime) {
      const std::uint32_t unit = GetU32<kByteOrder>(buf, at + 108);
      if (unit != kTimeUnitUs && unit != kTimeUnitMs) return Start::kGarbage;
    }
    *length = size;
    return Start::kBinary;
  }
  if (!IsPrintable(b0)) return Start::kGarbage;
  for (std::size_t i = 0; i < avail && i <= max_line_; ++i) {
    const std::uint8_t b = buf[at + i];
    if (b == kCr || b == kLf) {
      *length = i;
      return Start::kLine;
    }
    if (!IsPrintable(b) && b != kTab) return Start::kGarbage;
  }
  return avail > max_line_ ? Start::kGarbage : Start::kNeedMore;
}

std::optional<Packet> StreamSplitter::Next() {
  std::size_t garbage = 0;
  auto garbage_packet = [&]() {
    Packet p;
    p.kind = Packet::Kind::kGarbage;
    p.offset = consumed_;
    p.bytes.assign(buffer_.begin() + static_cast<std::ptrdiff_t>(start_),
                   buffer_.begin() + static_cast<std::ptrdiff_t>(start_ + garbage));
    p.error = Error{ErrorCode::kParse,
                    "DSA3217: skipped " + std::to_string(garbage) +
                        " bytes that are neither an ASCII line nor a known binary packet",
                    {},
                    0,
                    consumed_};
    Consume(garbage);
    return p;
  };
  while (start_ + garbage < buffer_.size()) {
    std::size_t length = 0;
    const Start kind = Classify(start_ + garbage, &length);
    if (kind == Start::kGarbage) {
      ++garbage;
      continue;
    }
    if (garbage > 0) return garbage_packet();
    switch (kind) {
      case Start::kNeedMore:
        return std::nullopt;
      case Start::kTerminator:
        Consume(length);
        continue;
      case Start::kLine: {
        Packet p;
        p.kind = Packet::Kind::kLine;
        p.offset = consumed_;
        p.line.assign(buffer_.begin() + static_cast<std::ptrdiff_t>(start_),
                      buffer_.begin() + static_cast<std::ptrdiff_t>(start_ + length));
        Consume(length + 1);  // a second terminator byte (CR LF, LF CR) is skipped next time
        return p;
      }
      case Start::kBinary: {
        Packet p;
        p.kind = Packet::Kind::kBinary;
        p.offset = consumed_;
        p.type = GetU16<kByteOrder>(buffer_, start_);
        p.bytes.assign(buffer_.begin() + static_cast<std::ptrdiff_t>(start_),
                       buffer_.begin() + static_cast<std::ptrdiff_t>(start_ + length));
        Consume(length);
        return p;
      }
      case Start::kGarbage:
        break;
    }
  }
  if (garbage > 0) return garbage_packet();
  return std::nullopt;
}

}  // namespace probecal::traverse::dsa3217
