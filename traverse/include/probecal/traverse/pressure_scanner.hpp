// Pressure acquisition: a scanner samples its channels at a frame rate and delivers blocks of
// frames. Blocks carry the device frame index of their first frame, the actual rate, device and
// host timestamps, and flags for gaps (frames the device numbered but we never got), overflows
// and saturated values, so nothing lost goes unnoticed. Drivers: Scanivalve DSA3217 (TCP) and the
// framed serial streamer of microcontroller DAQs (docs/serial-streamer.md); an MCC uldaq driver
// fits the same interface.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "probecal/core/clock.hpp"
#include "probecal/core/error.hpp"

namespace probecal::traverse {

enum class ScanQuantity { kPressurePa, kVolts, kCounts };

struct ScanConfig {
  std::vector<int> channels;  // device channel numbers (0-based) delivered, in this order
  double rate_hz = 100.0;     // requested frame rate
  std::size_t block_frames = 50;
  int averaging = 1;  // device-side averaging, where the device has it

  [[nodiscard]] Status Validate() const;
};

enum BlockFlag : std::uint32_t {
  kBlockGap = 1U << 0,        // frames missing before or inside this block (see missing_frames)
  kBlockOverflow = 1U << 1,   // device or host buffer overrun reported
  kBlockSaturated = 1U << 2,  // a value at the sensor's range limit
};

struct PressureBlock {
  std::uint64_t first_frame = 0;  // device frame index of row 0
  std::size_t frames = 0;
  std::size_t channels = 0;
  std::vector<double> values;              // frames x channels, row-major, in `quantity` units
  std::vector<double> device_time_s;       // per frame, the device's clock
  std::vector<std::uint64_t> frame_index;  // per frame (consecutive unless kBlockGap)
  Nanoseconds host_time{0};                // Clock::Now() when the block was complete
  double actual_rate_hz = 0.0;
  ScanQuantity quantity = ScanQuantity::kPressurePa;
  std::uint32_t flags = 0;
  std::uint64_t missing_frames = 0;

  [[nodiscard]] double At(std::size_t frame, std::size_t channel) const {
    return values[frame * channels + channel];
  }
};

class PressureScanner {
 public:
  virtual ~PressureScanner() = default;
  virtual Status Connect() = 0;
  virtual Status Configure(const ScanConfig& config) = 0;
  virtual Status Start() = 0;
  virtual Status Stop() = 0;
  // The next block of block_frames frames. Waits at most `timeout` of real time; with a virtual
  // clock the driver advances the clock by the time the missing frames need (the device then
  // produces them).
  virtual Result<PressureBlock> ReadBlock(std::chrono::milliseconds timeout) = 0;
  // Device-side zero (DSA3217 CALZ); kUnsupported where the device has none.
  virtual Status ZeroCalibration() = 0;
  [[nodiscard]] virtual std::string_view port() const = 0;
  [[nodiscard]] virtual std::string_view model() const = 0;
};

}  // namespace probecal::traverse
