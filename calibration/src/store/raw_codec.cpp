// Encoder and decoder of the raw-samples BLOB (format in raw_codec.hpp). The decoder checks every
// length against the bytes left, so a damaged blob is an error and never an out-of-bounds read.
#include "raw_codec.hpp"

#include <bit>
#include <string>

namespace probecal::calibration::store {
namespace {

constexpr std::uint8_t kMagic[4] = {'P', 'C', 'R', 'S'};

void PutU32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

void PutU64(std::vector<std::uint8_t>& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

void PutF64(std::vector<std::uint8_t>& out, double v) {
  PutU64(out, std::bit_cast<std::uint64_t>(v));
}

class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}

  [[nodiscard]] std::size_t left() const { return bytes_.size() - pos_; }

  bool U32(std::uint32_t& v) {
    if (left() < 4) return false;
    v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(bytes_[pos_ + i]) << (8 * i);
    pos_ += 4;
    return true;
  }

  bool U64(std::uint64_t& v) {
    if (left() < 8) return false;
    v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(bytes_[pos_ + i]) << (8 * i);
    pos_ += 8;
    return true;
  }

  bool F64(double& v) {
    std::uint64_t bits = 0;
    if (!U64(bits)) return false;
    v = std::bit_cast<double>(bits);
    return true;
  }

  bool Magic() {
    if (left() < 4) return false;
    for (int i = 0; i < 4; ++i) {
      if (bytes_[pos_ + i] != kMagic[i]) return false;
    }
    pos_ += 4;
    return true;
  }

 private:
  std::span<const std::uint8_t> bytes_;
  std::size_t pos_ = 0;
};

std::unexpected<Error> Bad(const std::string& what) {
  return MakeError(ErrorCode::kParse, "raw samples blob: " + what);
}

}  // namespace

std::size_t LongestRole(const RawSamples& raw) {
  std::size_t n = 0;
  for (const auto& v : raw.pa) n = std::max(n, v.size());
  return n;
}

std::vector<std::uint8_t> EncodeRawSamples(const RawSamples& raw) {
  std::size_t values = 0;
  std::uint32_t mask = 0;
  for (int r = 0; r < traverse::kChannelRoleCount; ++r) {
    if (raw.pa[r].empty()) continue;
    mask |= 1U << r;
    values += raw.pa[r].size();
  }
  std::vector<std::uint8_t> out;
  out.reserve(28 + 8 * (values + traverse::kChannelRoleCount));
  out.insert(out.end(), std::begin(kMagic), std::end(kMagic));
  PutU32(out, kRawFormatVersion);
  PutF64(out, raw.rate_hz);
  PutU64(out, raw.first_frame);
  PutU32(out, mask);
  for (int r = 0; r < traverse::kChannelRoleCount; ++r) {
    if (raw.pa[r].empty()) continue;
    PutU64(out, raw.pa[r].size());
    for (double v : raw.pa[r]) PutF64(out, v);
  }
  return out;
}

Result<RawSamples> DecodeRawSamples(std::span<const std::uint8_t> bytes) {
  Reader in(bytes);
  if (!in.Magic()) return Bad("not a probecal raw-samples blob (bad magic)");
  std::uint32_t version = 0;
  if (!in.U32(version)) return Bad("truncated header");
  if (version != kRawFormatVersion) {
    return Bad("format version " + std::to_string(version) +
               " is not supported (this build reads " + std::to_string(kRawFormatVersion) + ")");
  }
  RawSamples raw;
  std::uint32_t mask = 0;
  if (!in.F64(raw.rate_hz) || !in.U64(raw.first_frame) || !in.U32(mask)) {
    return Bad("truncated header");
  }
  if ((mask >> traverse::kChannelRoleCount) != 0) return Bad("unknown channel roles in the mask");
  for (int r = 0; r < traverse::kChannelRoleCount; ++r) {
    if ((mask & (1U << r)) == 0) continue;
    std::uint64_t count = 0;
    if (!in.U64(count)) return Bad("truncated role header");
    if (count == 0 || count > in.left() / 8) {
      return Bad("role " + std::string(traverse::ToString(static_cast<traverse::ChannelRole>(r))) +
                 ": " + std::to_string(count) + " values do not fit the blob");
    }
    auto& v = raw.pa[r];
    v.resize(static_cast<std::size_t>(count));
    for (double& x : v) in.F64(x);
  }
  if (in.left() != 0) return Bad(std::to_string(in.left()) + " trailing bytes");
  return raw;
}

}  // namespace probecal::calibration::store
