// Simulated serial-streamer DAQ (see streamer_device.hpp).
#include "probecal/traverse/streamer_device.hpp"

#include <algorithm>
#include <cmath>

namespace probecal::traverse {

using streamer::Verb;

StreamerDevice::StreamerDevice(std::shared_ptr<SimulatedSignals> signals,
                               StreamerDeviceOptions options)
    : signals_(std::move(signals)), options_(std::move(options)) {
  const int signal_channels = signals_ ? signals_->channels() : 0;
  channels_ = options_.channels > 0 ? options_.channels : signal_channels;
  channels_ = std::clamp(channels_, 1, streamer::kMaxChannels);
  for (int c = 0; c < channels_; ++c) selected_.push_back(c);
  sample_.resize(static_cast<std::size_t>(std::max(signal_channels, 0)));
}

void StreamerDevice::InjectGarbage(std::vector<std::uint8_t> bytes,
                                   std::optional<std::uint32_t> after_sequence) {
  if (!after_sequence) {
    output_.insert(output_.end(), bytes.begin(), bytes.end());
    return;
  }
  garbage_.emplace_back(after_sequence, std::move(bytes));
}

void StreamerDevice::Reply(bool ok, const std::string& text) {
  const std::string line = streamer::FormatReply({ok, text});
  output_.insert(output_.end(), line.begin(), line.end());
}

void StreamerDevice::Receive(std::span<const std::uint8_t> bytes, Nanoseconds now) {
  if (!responding_) return;
  EmitFrames(now);
  last_input_ = now;
  input_.append(bytes.begin(), bytes.end());
  while (true) {
    const auto end = input_.find_first_of("\r\n");
    if (end == std::string::npos) break;
    const std::string line = input_.substr(0, end);
    input_.erase(0, end + 1);
    if (!line.empty()) Execute(line, now);
  }
  if (input_.size() > streamer::kMaxLine) {
    input_.clear();
    Reply(false, "line too long");
  }
}

void StreamerDevice::Execute(const std::string& line, Nanoseconds now) {
  auto command = streamer::ParseCommand(line);
  if (!command) {
    Reply(false, command.error().message);
    return;
  }
  switch (command->verb) {
    case Verb::kIdQuery:
      Reply(true, streamer::FormatIdentity({options_.model, channels_, options_.max_rate_hz}));
      return;
    case Verb::kRate: {
      if (streaming_) return Reply(false, "busy: STOP first");
      if (command->rate_hz > options_.max_rate_hz) return Reply(false, "rate above maximum");
      const auto period = static_cast<std::int64_t>(std::llround(1e6 / command->rate_hz));
      if (period < 1) return Reply(false, "rate above maximum");
      period_us_ = period;
      Reply(true, streamer::FormatNumber(1e6 / static_cast<double>(period_us_)));
      return;
    }
    case Verb::kChannels: {
      if (streaming_) return Reply(false, "busy: STOP first");
      auto sorted = command->channels;
      std::ranges::sort(sorted);
      if (std::ranges::adjacent_find(sorted) != sorted.end()) {
        return Reply(false, "channel listed twice");
      }
      if (sorted.size() > static_cast<std::size_t>(streamer::kMaxChannels) ||
          sorted.back() >= channels_) {
        return Reply(false, "no such channel");
      }
      selected_ = command->channels;
      Reply(true, "");
      return;
    }
    case Verb::kStart:
      if (!streaming_) {
        streaming_ = true;
        start_ = now;
        produced_ = 0;
      }
      Reply(true, "");
      return;
    case Verb::kStop:
      streaming_ = false;
      Reply(true, "");
      return;
  }
}

void StreamerDevice::EmitFrames(Nanoseconds now) {
  if (!streaming_) return;
  const Nanoseconds period = std::chrono::microseconds(period_us_);
  for (std::size_t emitted = 0; emitted < options_.max_frames_per_poll; ++emitted) {
    const Nanoseconds t = start_ + period * static_cast<std::int64_t>(produced_ + 1);
    if (t > now) return;
    const auto sequence = static_cast<std::uint32_t>(produced_);
    ++produced_;
    const bool drop =
        dropped_.contains(sequence) || (drop_every_ > 0 && (sequence + 1) % drop_every_ == 0);
    if (!drop) {
      const auto t_us = std::chrono::duration_cast<std::chrono::microseconds>(t);
      if (!sample_.empty()) signals_->Sample(t_us, sample_);
      streamer::Frame frame;
      frame.type = options_.payload;
      frame.sequence = sequence;
      frame.time_us = static_cast<std::uint64_t>(t_us.count());
      for (int c : selected_) {
        const auto i = static_cast<std::size_t>(c);
        frame.values.push_back(i < sample_.size() ? sample_[i] : 0.0);
      }
      auto bytes = streamer::EncodeFrame(frame);
      if (corrupted_.contains(sequence)) bytes[bytes.size() - 1] ^= 0x5A;
      output_.insert(output_.end(), bytes.begin(), bytes.end());
      ++frames_sent_;
    }
    for (auto it = garbage_.begin(); it != garbage_.end();) {
      if (it->first == sequence) {
        output_.insert(output_.end(), it->second.begin(), it->second.end());
        it = garbage_.erase(it);
      } else {
        ++it;
      }
    }
  }
}

void StreamerDevice::Poll(Nanoseconds now, std::vector<std::uint8_t>& out) {
  if (!responding_) return;
  EmitFrames(now);
  out.insert(out.end(), output_.begin(), output_.end());
  output_.clear();
}

std::optional<Nanoseconds> StreamerDevice::NextEventTime() const {
  if (!responding_) return std::nullopt;
  if (!output_.empty()) return last_input_;
  if (!streaming_) return std::nullopt;
  return start_ + std::chrono::microseconds(period_us_) * static_cast<std::int64_t>(produced_ + 1);
}

void StreamerDevice::Disconnected(Nanoseconds /*now*/) {
  streaming_ = false;
  input_.clear();
  output_.clear();
  disconnect_ = false;
}

}  // namespace probecal::traverse
