// Scanivalve DSA3217 (16-channel Ethernet pressure scanner, REFERENCE section 7) as a
// PressureScanner: a tcp: Transport, the pure codec of dsa3217_codec.hpp and this state machine
// (disconnected -> connected -> configured -> scanning). Frames arrive as binary 0x07 packets
// (EU in Pa plus a microsecond time field); the driver selects the configured channels, numbers
// frames from the module's frame counter (0 = first frame after SCAN), flags gaps, and takes
// device time from the time field (unwrapped across its 32-bit overflow).
//
// Assumed where REFERENCE 7 is silent (UNVERIFIED on hardware): SET sends no reply (so settings
// are checked with LIST S instead); a LIST answer has no end marker, so the driver reads "SET
// <NAME> <VALUE>" lines until the names it needs have come, and drops the rest before its next
// request; the VERSION answer is the first other line, with a leading "VERSION " removed.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "probecal/core/clock.hpp"
#include "probecal/traverse/dsa3217_codec.hpp"
#include "probecal/traverse/pressure_scanner.hpp"
#include "probecal/traverse/transport.hpp"

namespace probecal::traverse {

struct Dsa3217Options {
  // Real-time limits: a command's reply (VERSION, LIST) and a write.
  Milliseconds reply_timeout{1000};
  Milliseconds write_timeout{1000};
  // tcp: connect() limit (TransportOptions::connect_timeout).
  Milliseconds connect_timeout{2000};
  // Real time given to the module to deliver frames before, on a virtual clock, the driver
  // advances the clock again. Also the read slice on a real clock.
  Milliseconds frame_poll{50};
  // After STOP, input is drained until the line is quiet this long (real time).
  Milliseconds stop_drain{100};
  // CALZ: the module moves its calibration valves and measures zeros; drivers wait about 15 s
  // before the next command (REFERENCE 7.1; duration UNVERIFIED). Waited on the driver's Clock,
  // so it is instant on a virtual clock. Afterwards the driver checks the module answers again.
  Nanoseconds zero_wait = std::chrono::seconds(15);
  // Full-scale range of the module's sensors in Pa (ScanConfig has none): a value with
  // |p| >= saturation_limit_pa flags kBlockSaturated. nullopt: not checked.
  std::optional<double> saturation_limit_pa;
  // UNVERIFIED: the number the module gives the first frame after SCAN (frame_index 0).
  std::uint32_t first_frame_number = 1;
  // Read the settings back with LIST S after Configure and refuse a module that kept others.
  bool verify_settings = true;
};

// Settings LIST S must show after Configure (when Dsa3217Options::verify_settings).
inline constexpr std::array<std::string_view, 7> kDsa3217VerifiedSettings = {
    "EU", "BIN", "TIME", "UNITSCAN", "FPS", "AVG", "PERIOD"};

// Counters for what the stream carried besides the frames that went into blocks.
struct Dsa3217Stats {
  std::uint64_t frames = 0;        // frames decoded
  std::uint64_t garbage_runs = 0;  // resynchronisations
  std::uint64_t garbage_bytes = 0;
  std::uint64_t ignored_lines = 0;    // ASCII lines that were no awaited reply
  std::uint64_t ignored_packets = 0;  // binary packets that are not EU frames
  std::optional<Error> last_garbage;  // with the stream offset
};

class Dsa3217Scanner final : public PressureScanner {
 public:
  // Opens `port` ("tcp:192.168.1.50:23") in Connect().
  Dsa3217Scanner(std::string port, std::shared_ptr<Clock> clock, Dsa3217Options options = {});
  // Uses an open transport (tests, or a transport the caller opened).
  Dsa3217Scanner(std::unique_ptr<Transport> transport, std::shared_ptr<Clock> clock,
                 Dsa3217Options options = {});
  ~Dsa3217Scanner() override;

  // STOP (a module may still be scanning for an earlier client), VERSION, LIST I (MODEL must be
  // 3217 or 3218).
  Status Connect() override;
  // Channels 0..15. PERIOD/AVG from dsa3217::ChooseTiming(rate_hz, averaging); sends SET EU 1,
  // BIN 1, TIME 1, UNITSCAN PA, XSCANTRIG 0, FPS 0 (continuous), AVG, PERIOD.
  Status Configure(const ScanConfig& config) override;
  Status Start() override;  // SCAN
  Status Stop() override;   // STOP, then drain
  Result<PressureBlock> ReadBlock(std::chrono::milliseconds timeout) override;
  // CALZ, wait Dsa3217Options::zero_wait on the clock, then VERSION must answer. Not while
  // scanning.
  Status ZeroCalibration() override;
  [[nodiscard]] std::string_view port() const override { return port_; }
  [[nodiscard]] std::string_view model() const override { return "Scanivalve DSA3217"; }

  [[nodiscard]] const std::string& version() const { return version_; }
  [[nodiscard]] const std::string& module_model() const { return module_model_; }
  [[nodiscard]] std::optional<dsa3217::Timing> timing() const { return timing_; }
  [[nodiscard]] const Dsa3217Stats& stats() const { return stats_; }

 private:
  struct State;
  Status Send(std::string_view text);
  // Drops stale input (the rest of an earlier LIST), then sends a command that has a reply.
  Status Request(std::string_view text);
  // Next ASCII line (with `skip_settings`, "SET ..." lines are passed over); on a virtual clock,
  // advances it by `idle_advance` whenever the line is quiet, by `max_advance` in all.
  Result<std::string> ReadLine(Milliseconds timeout, bool skip_settings,
                               Nanoseconds idle_advance = Nanoseconds{0},
                               Nanoseconds max_advance = Nanoseconds{0});
  Result<std::vector<dsa3217::Setting>> ReadSettings(std::span<const std::string_view> wanted,
                                                     Milliseconds timeout);
  Status Drain(Milliseconds quiet);
  Status HandleFrame(const dsa3217::Frame& frame);
  void NoteGarbage(const dsa3217::Packet& packet);

  std::string port_;
  std::shared_ptr<Clock> clock_;
  Dsa3217Options options_;
  std::unique_ptr<Transport> transport_;
  std::unique_ptr<State> state_;
  std::string version_;
  std::string module_model_;
  std::optional<dsa3217::Timing> timing_;
  Dsa3217Stats stats_;
};

}  // namespace probecal::traverse
