#include "probecal/traverse/pressure_scanner.hpp"

#include <algorithm>
#include <cmath>

namespace probecal::traverse {

Status ScanConfig::Validate() const {
  if (channels.empty()) return MakeError(ErrorCode::kInvalidArgument, "scan: no channels");
  for (int c : channels) {
    if (c < 0) return MakeError(ErrorCode::kInvalidArgument, "scan: negative channel number");
  }
  auto sorted = channels;
  std::ranges::sort(sorted);
  if (std::ranges::adjacent_find(sorted) != sorted.end()) {
    return MakeError(ErrorCode::kInvalidArgument, "scan: a channel is listed twice");
  }
  if (!(rate_hz > 0.0 && std::isfinite(rate_hz))) {
    return MakeError(ErrorCode::kInvalidArgument, "scan: rate must be > 0 Hz");
  }
  if (block_frames == 0) return MakeError(ErrorCode::kInvalidArgument, "scan: block of 0 frames");
  if (averaging < 1) return MakeError(ErrorCode::kInvalidArgument, "scan: averaging must be >= 1");
  return {};
}

}  // namespace probecal::traverse
