// A simulated Scanivalve DSA3217 (SimulatedDevice): answers the ASCII commands of
// dsa3217_codec.hpp and, after SCAN, streams binary frames at 16 x PERIOD x AVG us in clock time
// (frame n at scan start + n intervals, numbered from Dsa3217DeviceOptions::first_frame_number),
// with values from a SimulatedSignals (Pa, channels beyond the signal's count read 0) converted to
// the UNITSCAN unit and a microsecond (TIME 1) or millisecond (TIME 2) time field taken from the
// clock. Faults for tests: dropped frames, garbage bytes, disconnect, silence.
//
// Assumed behaviour where REFERENCE 7 is silent (UNVERIFIED on hardware): SET, CLEAR, SAVE and
// SCAN send no reply; VERSION answers one line "VERSION <text>"; LIST S/I answer "SET <NAME>
// <VALUE>" lines; errors (bad SET value, unknown command) are kept for ERROR, one line each; while
// scanning only STOP is obeyed; during CALZ input is held until the zero is done.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "probecal/traverse/dsa3217_codec.hpp"
#include "probecal/traverse/simulated_device.hpp"
#include "probecal/traverse/simulated_signals.hpp"

namespace probecal::traverse {

struct Dsa3217DeviceOptions {
  std::string model = "3217";          // LIST I: SET MODEL <model>
  std::string version = "1.23";        // VERSION answer: "VERSION <version>"
  std::string serial_number = "9999";  // LIST I: SET SN <n>
  std::uint32_t first_frame_number = 1;
  // CALZ keeps the module busy this long (clock time); it then corrects each channel's zero.
  Nanoseconds calz_duration = std::chrono::seconds(10);
  // Zero drift of each sensor in Pa, added to the signal until a CALZ removes it.
  std::array<double, dsa3217::kChannels> zero_drift_pa{};
  // At most this many frames per Poll, so one Poll stays well below the 1 MiB a DeviceServer
  // buffers; a large jump of the clock is delivered over several Polls.
  std::size_t max_frames_per_poll = 2048;
};

class Dsa3217Device final : public SimulatedDevice {
 public:
  explicit Dsa3217Device(std::shared_ptr<SimulatedSignals> signals,
                         Dsa3217DeviceOptions options = {});

  void Receive(std::span<const std::uint8_t> bytes, Nanoseconds now) override;
  void Poll(Nanoseconds now, std::vector<std::uint8_t>& out) override;
  [[nodiscard]] std::optional<Nanoseconds> NextEventTime() const override;
  [[nodiscard]] bool WantsDisconnect() const override { return disconnect_; }
  void Disconnected(Nanoseconds now) override;

  // ---- fault injection ----
  void DropFrame(std::uint32_t frame_number) { dropped_.insert(frame_number); }
  void DropEveryNth(std::uint32_t n) { drop_every_ = n; }  // frame numbers divisible by n; 0 off
  // `bytes` are sent right after frame `after_frame` (0: with the next output).
  void InjectGarbage(std::vector<std::uint8_t> bytes, std::uint32_t after_frame = 0);
  void Disconnect() { disconnect_ = true; }
  // A silent module ignores input and sends nothing (not even frames) until set responding.
  void SetResponding(bool responding) { responding_ = responding; }

  // ---- inspection ----
  [[nodiscard]] bool scanning() const { return scanning_; }
  [[nodiscard]] bool busy() const { return busy_until_.has_value(); }
  [[nodiscard]] std::string setting(const std::string& name) const;
  [[nodiscard]] std::uint64_t frames_sent() const { return frames_sent_; }
  [[nodiscard]] std::uint64_t scans_started() const { return scans_started_; }
  [[nodiscard]] std::uint64_t zero_calibrations() const { return zero_calibrations_; }
  [[nodiscard]] const std::vector<std::string>& errors() const { return errors_; }

 private:
  void ProcessInput(Nanoseconds now);
  void Execute(const dsa3217::Command& command, Nanoseconds now);
  void StartScan(Nanoseconds now);
  void EmitFrames(Nanoseconds now);
  void EmitGarbage(std::uint32_t after_frame);
  void Reply(std::string_view text);
  [[nodiscard]] int IntSetting(const std::string& name) const;
  [[nodiscard]] Nanoseconds interval() const;

  std::shared_ptr<SimulatedSignals> signals_;
  Dsa3217DeviceOptions options_;
  std::map<std::string, std::string> settings_;
  std::string input_;
  std::vector<std::uint8_t> output_;
  std::vector<std::string> errors_;
  std::array<double, dsa3217::kChannels> zero_correction_pa_{};
  std::vector<double> sample_;

  bool scanning_ = false;
  Nanoseconds scan_start_{0};
  std::uint64_t scan_frames_ = 0;  // frames produced (sent or dropped) in this scan
  double unit_pa_ = 1.0;           // Pa per UNITSCAN unit
  std::optional<Nanoseconds> busy_until_;
  Nanoseconds last_input_{0};

  std::set<std::uint32_t> dropped_;
  std::uint32_t drop_every_ = 0;
  std::vector<std::pair<std::uint32_t, std::vector<std::uint8_t>>> garbage_;
  bool disconnect_ = false;
  bool responding_ = true;

  std::uint64_t frames_sent_ = 0;
  std::uint64_t scans_started_ = 0;
  std::uint64_t zero_calibrations_ = 0;
};

// Pa per unit for the UNITSCAN units the simulator converts to (PA, KPA, MPA, BAR, MBAR, PSI, ATM,
// TORR, MMHG, INHG, INH2O, CMH2O, NM2, KNM2, PSF); nullopt for the others.
[[nodiscard]] std::optional<double> Dsa3217PascalPerUnit(std::string_view unit);

}  // namespace probecal::traverse
