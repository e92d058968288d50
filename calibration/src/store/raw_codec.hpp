// Private to the probe store: the BLOB format of a point's raw samples (table raw_samples).
// Written byte by byte, so the file reads the same on any host (no struct memcpy, no padding):
//   "PCRS"  magic, 4 bytes
//   u32     format version (1)
//   f64     rate_hz
//   u64     first_frame
//   u32     mask of the roles present (bit r = traverse::ChannelRole r; a role is present when
//           its vector is not empty)
//   per present role, ascending: u64 count, then count f64 values
// All integers and IEEE-754 doubles little-endian; doubles keep their exact bits (NaN too).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "probecal/calibration/sweep_point.hpp"
#include "probecal/core/error.hpp"

namespace probecal::calibration::store {

inline constexpr std::uint32_t kRawFormatVersion = 1;

std::vector<std::uint8_t> EncodeRawSamples(const RawSamples& raw);
// kParse error (without file context) when the bytes are not a valid blob.
Result<RawSamples> DecodeRawSamples(std::span<const std::uint8_t> bytes);
// Longest role of `raw` (RawSamples::frames() is the sweep area's).
std::size_t LongestRole(const RawSamples& raw);

}  // namespace probecal::calibration::store
