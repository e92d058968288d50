// Block assembly, counter unwrapping and the frame read step (see block_assembler.hpp).
#include "block_assembler.hpp"

#include <algorithm>
#include <cmath>

namespace probecal::traverse::acquisition_detail {

std::int64_t CounterUnwrapper::Next(std::uint32_t raw) {
  if (!has_last_) {
    has_last_ = true;
    last_ = raw;
  } else {
    last_ += static_cast<std::int32_t>(raw - last_raw_);
  }
  last_raw_ = raw;
  return last_;
}

void BlockAssembler::Configure(std::size_t channels, std::size_t block_frames, double rate_hz,
                               ScanQuantity quantity, std::optional<double> saturation_limit) {
  channels_ = channels;
  block_frames_ = std::max<std::size_t>(block_frames, 1);
  rate_hz_ = rate_hz;
  quantity_ = quantity;
  saturation_limit_ = saturation_limit;
  Reset();
}

void BlockAssembler::Reset() {
  next_index_ = 0;
  StartBlock();
}

void BlockAssembler::StartBlock() {
  block_ = PressureBlock{};
  block_.channels = channels_;
  block_.actual_rate_hz = rate_hz_;
  block_.quantity = quantity_;
  block_.values.reserve(block_frames_ * channels_);
  block_.device_time_s.reserve(block_frames_);
  block_.frame_index.reserve(block_frames_);
}

Status BlockAssembler::Add(std::int64_t index, double device_time_s,
                           std::span<const double> values) {
  if (index < next_index_) {
    return MakeError(ErrorCode::kIo, "frame counter went back (frame " + std::to_string(index) +
                                         " after " + std::to_string(next_index_ - 1) +
                                         "); did the device restart its scan?");
  }
  if (index > next_index_) {
    block_.flags |= kBlockGap;
    block_.missing_frames += static_cast<std::uint64_t>(index - next_index_);
  }
  if (block_.frames == 0) block_.first_frame = static_cast<std::uint64_t>(index);
  next_index_ = index + 1;
  for (double v : values) {
    if (saturation_limit_ && std::abs(v) >= *saturation_limit_) block_.flags |= kBlockSaturated;
    block_.values.push_back(v);
  }
  block_.device_time_s.push_back(device_time_s);
  block_.frame_index.push_back(static_cast<std::uint64_t>(index));
  ++block_.frames;
  return {};
}

PressureBlock BlockAssembler::Take(Nanoseconds host_time) {
  PressureBlock out = std::move(block_);
  out.host_time = host_time;
  StartBlock();
  return out;
}

Result<std::size_t> ReadFrameBytes(Transport& transport, Clock& clock,
                                   std::span<std::uint8_t> buffer,
                                   std::chrono::steady_clock::time_point deadline,
                                   FrameReadStep& step) {
  using std::chrono::steady_clock;
  // What is there already, without waiting.
  auto n = transport.Read(buffer, Milliseconds{0});
  if (!n || *n > 0) return n;
  bool polled_empty = false;
  while (true) {
    if (clock.IsVirtual() && step.idle_advance > Nanoseconds::zero() &&
        step.advance_budget > Nanoseconds::zero()) {
      const Nanoseconds d = std::min(step.idle_advance, step.advance_budget);
      clock.SleepFor(d);
      step.advance_budget -= d;
    } else if (clock.IsVirtual() && polled_empty && step.fallback_advance > Nanoseconds::zero()) {
      clock.SleepFor(step.fallback_advance);
    }
    const auto now = steady_clock::now();
    if (now >= deadline) return std::size_t{0};
    const auto left = std::chrono::ceil<Milliseconds>(deadline - now);
    n = transport.Read(buffer, std::min(left, step.poll));
    if (!n || *n > 0) return n;
    polled_empty = true;
  }
}

std::unexpected<Error> PortError(const std::string& port, ErrorCode code, std::string message) {
  return std::unexpected(Error{code, std::move(message), port, 0, -1});
}

}  // namespace probecal::traverse::acquisition_detail
