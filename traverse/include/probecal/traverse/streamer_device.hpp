// A simulated microcontroller DAQ speaking the serial streamer protocol (docs/serial-streamer.md)
// as a SimulatedDevice: answers ID?, RATE, CHANNELS, START and STOP, and while started sends one
// frame per period in clock time (frame k, sequence k from 0, at start + (k + 1) periods, the
// period being a whole number of microseconds as an MCU timer gives it), with the selected
// channels of a SimulatedSignals (values in the payload's unit) and the clock as device time.
// Faults for tests: dropped frames, corrupted CRCs, garbage bytes, disconnect, silence.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "probecal/traverse/simulated_device.hpp"
#include "probecal/traverse/simulated_signals.hpp"
#include "probecal/traverse/streamer_codec.hpp"

namespace probecal::traverse {

struct StreamerDeviceOptions {
  std::string model = "probecal-sim";
  int channels = 0;  // channels the device has; 0: those of the signals
  double max_rate_hz = 2000.0;
  streamer::PayloadType payload = streamer::PayloadType::kPascalF32;
  // At most this many frames per Poll, so one Poll stays well below the 1 MiB a DeviceServer
  // buffers; a large jump of the clock is delivered over several Polls.
  std::size_t max_frames_per_poll = 2048;
};

class StreamerDevice final : public SimulatedDevice {
 public:
  explicit StreamerDevice(std::shared_ptr<SimulatedSignals> signals,
                          StreamerDeviceOptions options = {});

  void Receive(std::span<const std::uint8_t> bytes, Nanoseconds now) override;
  void Poll(Nanoseconds now, std::vector<std::uint8_t>& out) override;
  [[nodiscard]] std::optional<Nanoseconds> NextEventTime() const override;
  [[nodiscard]] bool WantsDisconnect() const override { return disconnect_; }
  void Disconnected(Nanoseconds now) override;

  // ---- fault injection ----
  void DropFrame(std::uint32_t sequence) { dropped_.insert(sequence); }
  void DropEveryNth(std::uint32_t n) { drop_every_ = n; }  // sequences k with (k + 1) % n == 0
  void CorruptCrc(std::uint32_t sequence) { corrupted_.insert(sequence); }
  // `bytes` go out right after frame `after_sequence` (nullopt: with the next output).
  void InjectGarbage(std::vector<std::uint8_t> bytes,
                     std::optional<std::uint32_t> after_sequence = std::nullopt);
  void Disconnect() { disconnect_ = true; }
  void SetResponding(bool responding) { responding_ = responding; }

  // ---- inspection ----
  [[nodiscard]] bool streaming() const { return streaming_; }
  [[nodiscard]] std::int64_t period_us() const { return period_us_; }
  [[nodiscard]] const std::vector<int>& selected() const { return selected_; }
  [[nodiscard]] std::uint64_t frames_sent() const { return frames_sent_; }

 private:
  void Execute(const std::string& line, Nanoseconds now);
  void EmitFrames(Nanoseconds now);
  void Reply(bool ok, const std::string& text);

  std::shared_ptr<SimulatedSignals> signals_;
  StreamerDeviceOptions options_;
  int channels_ = 0;
  std::vector<int> selected_;
  std::int64_t period_us_ = 10000;  // 100 Hz after power-on
  bool streaming_ = false;
  Nanoseconds start_{0};
  std::uint64_t produced_ = 0;  // frames produced (sent or dropped) since START
  std::string input_;
  std::vector<std::uint8_t> output_;
  std::vector<double> sample_;
  Nanoseconds last_input_{0};

  std::set<std::uint32_t> dropped_;
  std::set<std::uint32_t> corrupted_;
  std::uint32_t drop_every_ = 0;
  std::vector<std::pair<std::optional<std::uint32_t>, std::vector<std::uint8_t>>> garbage_;
  bool disconnect_ = false;
  bool responding_ = true;
  std::uint64_t frames_sent_ = 0;
};

}  // namespace probecal::traverse
