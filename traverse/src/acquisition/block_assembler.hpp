// What both pressure-scanner drivers share: turning a stream of numbered frames into
// PressureBlocks (gap and saturation flags, counters that wrap), and the read step that, on a
// virtual clock, advances the clock by the time the missing frames need. Internal to the area.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "probecal/core/clock.hpp"
#include "probecal/core/error.hpp"
#include "probecal/traverse/pressure_scanner.hpp"
#include "probecal/traverse/transport.hpp"

namespace probecal::traverse::acquisition_detail {

// Extends a 32-bit counter that wraps (frame numbers, time fields) to 64 bits. A step is the
// signed 32-bit difference to the previous value, so a counter that goes back stays detectable.
class CounterUnwrapper {
 public:
  void Reset() { has_last_ = false; }
  // The unwrapped value; the first value after Reset is taken as is.
  std::int64_t Next(std::uint32_t raw);

 private:
  bool has_last_ = false;
  std::uint32_t last_raw_ = 0;
  std::int64_t last_ = 0;
};

// Collects frames into blocks. Frame indices are 0-based counts since the scan started; a jump
// forward flags kBlockGap on the block that receives the first frame after the jump (so a gap
// between blocks is reported on the later one) and adds to missing_frames.
class BlockAssembler {
 public:
  void Configure(std::size_t channels, std::size_t block_frames, double rate_hz,
                 ScanQuantity quantity, std::optional<double> saturation_limit);
  // A new scan: the next frame expected is index 0.
  void Reset();
  // kIo error (the caller adds the port) when `index` is not after the previous frame.
  Status Add(std::int64_t index, double device_time_s, std::span<const double> values);
  void SetOverflow() { block_.flags |= kBlockOverflow; }
  // The unit of this and later blocks (a streamer says it in every frame).
  void SetQuantity(ScanQuantity quantity) {
    quantity_ = quantity;
    block_.quantity = quantity;
  }
  [[nodiscard]] bool complete() const { return block_.frames >= block_frames_; }
  [[nodiscard]] std::size_t frames() const { return block_.frames; }
  [[nodiscard]] std::size_t missing_in_block() const { return block_frames_ - block_.frames; }
  [[nodiscard]] std::int64_t next_index() const { return next_index_; }
  // The finished block (host_time set); starts the next one.
  PressureBlock Take(Nanoseconds host_time);

 private:
  void StartBlock();

  std::size_t channels_ = 0;
  std::size_t block_frames_ = 1;
  double rate_hz_ = 0.0;
  ScanQuantity quantity_ = ScanQuantity::kPressurePa;
  std::optional<double> saturation_limit_;
  std::int64_t next_index_ = 0;
  PressureBlock block_;
};

// How a driver waits for frame bytes. With a virtual clock nothing happens unless someone moves
// time, so when the transport has nothing, the clock is advanced by `idle_advance` (the time the
// frames still missing need) and the device gets `poll` of real time to deliver them.
struct FrameReadStep {
  Milliseconds poll{50};
  Nanoseconds idle_advance{0};
  // Total the clock may still be advanced (decremented as it is used): a transport that returns
  // at once when idle must not run the clock away while the real deadline approaches.
  Nanoseconds advance_budget = Nanoseconds::max();
  // Once the budget is spent: advance this much, but only after a whole poll found nothing (a
  // frame the device dropped, or a slow device). Zero: never.
  Nanoseconds fallback_advance{0};
};

// Reads bytes into `buffer`: > 0 bytes, 0 when the real-time `deadline` passed, or the
// transport's error (disconnect).
Result<std::size_t> ReadFrameBytes(Transport& transport, Clock& clock,
                                   std::span<std::uint8_t> buffer,
                                   std::chrono::steady_clock::time_point deadline,
                                   FrameReadStep& step);

// Error{code, message, file = port}.
std::unexpected<Error> PortError(const std::string& port, ErrorCode code, std::string message);

}  // namespace probecal::traverse::acquisition_detail
