// The framed serial streamer of our microcontroller DAQs (docs/serial-streamer.md) as a
// PressureScanner: a serial: or tty: Transport, the pure codec of streamer_codec.hpp and this
// state machine. Frame indices come from the frames' sequence numbers (0 = first frame after
// START; jumps are gaps), device time from their microsecond timestamps, the block's quantity
// from their payload type. The device has no zero calibration (ZeroCalibration: kUnsupported).
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "probecal/core/clock.hpp"
#include "probecal/traverse/pressure_scanner.hpp"
#include "probecal/traverse/streamer_codec.hpp"
#include "probecal/traverse/transport.hpp"

namespace probecal::traverse {

struct StreamerOptions {
  SerialSettings serial{.baud = 115200};  // serial: / tty: line settings
  Milliseconds reply_timeout{500};        // real time for one OK/ERR reply
  Milliseconds write_timeout{500};
  // Real time given to the device to deliver frames before, on a virtual clock, the driver
  // advances the clock again; also the read slice on a real clock.
  Milliseconds frame_poll{50};
  // |value| >= saturation_limit (in the payload's unit: Pa, V or counts) flags kBlockSaturated;
  // nullopt: not checked. E.g. 32767 for a 16-bit ADC sending counts.
  std::optional<double> saturation_limit;
};

struct StreamerStats {
  std::uint64_t frames = 0;
  std::uint64_t crc_errors = 0;
  std::uint64_t header_errors = 0;
  std::uint64_t garbage_bytes = 0;
  std::uint64_t ignored_lines = 0;  // lines that were not the awaited reply
  std::optional<Error> last_error;  // last decoder error, with the stream offset
};

class StreamerScanner final : public PressureScanner {
 public:
  StreamerScanner(std::string port, std::shared_ptr<Clock> clock, StreamerOptions options = {});
  StreamerScanner(std::unique_ptr<Transport> transport, std::shared_ptr<Clock> clock,
                  StreamerOptions options = {});
  ~StreamerScanner() override;

  // STOP (the device may still stream for an earlier session), then ID?.
  Status Connect() override;
  // RATE (the device answers the rate it runs at) and CHANNELS. `averaging` must be 1.
  Status Configure(const ScanConfig& config) override;
  Status Start() override;  // START
  Status Stop() override;   // STOP; frames before its OK are dropped
  Result<PressureBlock> ReadBlock(std::chrono::milliseconds timeout) override;
  Status ZeroCalibration() override;  // kUnsupported
  [[nodiscard]] std::string_view port() const override { return port_; }
  [[nodiscard]] std::string_view model() const override { return "serial streamer"; }

  [[nodiscard]] const streamer::Identity& identity() const { return identity_; }
  [[nodiscard]] double actual_rate_hz() const { return rate_hz_; }
  [[nodiscard]] const StreamerStats& stats() const { return stats_; }

 private:
  struct State;
  // Sends `command` and waits for its reply; frames met on the way go into blocks when
  // `keep_frames`, else are dropped.
  Result<streamer::Reply> Transact(const streamer::Command& command, bool keep_frames);
  Status HandleFrame(const streamer::Frame& frame);
  void NoteError(const streamer::Event& event);

  std::string port_;
  std::shared_ptr<Clock> clock_;
  StreamerOptions options_;
  std::unique_ptr<Transport> transport_;
  std::unique_ptr<State> state_;
  streamer::Identity identity_;
  double rate_hz_ = 0.0;
  StreamerStats stats_;
};

}  // namespace probecal::traverse
