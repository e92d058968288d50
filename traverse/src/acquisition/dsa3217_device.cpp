// Simulated DSA3217: command handling and clock-driven frame streaming (see dsa3217_device.hpp).
#include "probecal/traverse/dsa3217_device.hpp"

#include <algorithm>
#include <charconv>

namespace probecal::traverse {
namespace {

using namespace dsa3217;  // NOLINT(google-build-using-namespace)

struct UnitFactor {
  std::string_view unit;
  double pa;
};
constexpr std::array<UnitFactor, 15> kUnitFactors = {{{"PA", 1.0},
                                                      {"NM2", 1.0},
                                                      {"KPA", 1e3},
                                                      {"KNM2", 1e3},
                                                      {"MPA", 1e6},
                                                      {"BAR", 1e5},
                                                      {"MBAR", 100.0},
                                                      {"PSI", 6894.757293168361},
                                                      {"ATM", 101325.0},
                                                      {"TORR", 101325.0 / 760.0},
                                                      {"MMHG", 133.322387415},
                                                      {"INHG", 3386.388640341},
                                                      {"INH2O", 249.08891},
                                                      {"CMH2O", 98.0665},
                                                      {"PSF", 47.88025898}}};

// Scan settings in the order LIST S shows them.
constexpr std::array<std::string_view, 10> kScanSettings = {
    "AVG", "PERIOD", "FPS", "XSCANTRIG", "EU", "UNITSCAN", "BIN", "TIME", "QPKTS", "SIM"};

}  // namespace

std::optional<double> Dsa3217PascalPerUnit(std::string_view unit) {
  for (const auto& f : kUnitFactors) {
    if (f.unit == unit) return f.pa;
  }
  return std::nullopt;
}

Dsa3217Device::Dsa3217Device(std::shared_ptr<SimulatedSignals> signals,
                             Dsa3217DeviceOptions options)
    : signals_(std::move(signals)), options_(std::move(options)) {
  // Power-on settings of the simulator (the module's own defaults are not documented).
  settings_ = {{"AVG", "16"},  {"PERIOD", "500"},   {"FPS", "1"}, {"XSCANTRIG", "0"},
               {"EU", "1"},    {"UNITSCAN", "PSI"}, {"BIN", "0"}, {"TIME", "0"},
               {"QPKTS", "0"}, {"SIM", "0"}};
  sample_.resize(static_cast<std::size_t>(std::max(signals_ ? signals_->channels() : 0, 0)));
}

std::string Dsa3217Device::setting(const std::string& name) const {
  const auto it = settings_.find(name);
  return it == settings_.end() ? std::string() : it->second;
}

int Dsa3217Device::IntSetting(const std::string& name) const {
  const std::string v = setting(name);
  int out = 0;
  std::from_chars(v.data(), v.data() + v.size(), out);
  return out;
}

Nanoseconds Dsa3217Device::interval() const {
  return std::chrono::microseconds(FrameIntervalUs(IntSetting("PERIOD"), IntSetting("AVG")));
}

void Dsa3217Device::InjectGarbage(std::vector<std::uint8_t> bytes, std::uint32_t after_frame) {
  garbage_.emplace_back(after_frame, std::move(bytes));
  if (after_frame == 0) EmitGarbage(0);
}

void Dsa3217Device::EmitGarbage(std::uint32_t after_frame) {
  for (auto it = garbage_.begin(); it != garbage_.end();) {
    if (it->first == after_frame) {
      output_.insert(output_.end(), it->second.begin(), it->second.end());
      it = garbage_.erase(it);
    } else {
      ++it;
    }
  }
}

void Dsa3217Device::Reply(std::string_view text) {
  output_.insert(output_.end(), text.begin(), text.end());
}

void Dsa3217Device::Receive(std::span<const std::uint8_t> bytes, Nanoseconds now) {
  if (!responding_) return;
  EmitFrames(now);  // frames due before the command was received go out first
  input_.append(bytes.begin(), bytes.end());
  last_input_ = now;
  ProcessInput(now);
}

void Dsa3217Device::ProcessInput(Nanoseconds now) {
  while (!busy_until_) {
    const auto end = input_.find_first_of("\r\n");
    if (end == std::string::npos) return;
    const std::string line = input_.substr(0, end);
    input_.erase(0, end + 1);
    if (line.empty()) continue;
    auto command = ParseCommand(line);
    if (!command) {
      errors_.push_back(command.error().message);
      continue;
    }
    Execute(*command, now);
  }
}

void Dsa3217Device::Execute(const Command& command, Nanoseconds now) {
  if (scanning_ && command.verb != Verb::kStop) {
    errors_.push_back("command ignored while scanning");
    return;
  }
  switch (command.verb) {
    case Verb::kSet: {
      if (auto ok = ValidateSetting(command.name, command.value); !ok) {
        errors_.push_back(ok.error().message);
        return;
      }
      std::string value = command.value;
      if (command.name == "UNITSCAN") {
        for (char& c : value) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      }
      settings_[command.name] = value;
      return;
    }
    case Verb::kScan:
      StartScan(now);
      return;
    case Verb::kStop:
      scanning_ = false;
      return;
    case Verb::kCalz:
      busy_until_ = now + options_.calz_duration;
      zero_correction_pa_ = options_.zero_drift_pa;
      ++zero_calibrations_;
      return;
    case Verb::kList:
      if (command.name == "S") {
        for (auto name : kScanSettings) {
          Reply(FormatSettingLine({std::string(name), setting(std::string(name))}));
        }
      } else if (command.name == "I") {
        Reply(FormatSettingLine({"MODEL", options_.model}));
        Reply(FormatSettingLine({"SN", options_.serial_number}));
        Reply(FormatSettingLine({"VER", options_.version}));
      } else {
        errors_.push_back("LIST " + command.name + " not simulated");
      }
      return;
    case Verb::kVersion:
      Reply("VERSION " + options_.version + "\r\n");
      return;
    case Verb::kStatus: {
      const auto packet = EncodeStatusPacket(busy_until_ ? "CALZ" : "READY");
      output_.insert(output_.end(), packet.begin(), packet.end());
      return;
    }
    case Verb::kClear:
      errors_.clear();
      return;
    case Verb::kError:
      for (const auto& e : errors_) Reply("ERROR " + e + "\r\n");
      return;
    case Verb::kSave:
      return;
  }
}

void Dsa3217Device::StartScan(Nanoseconds now) {
  if (setting("BIN") != "1" || IntSetting("EU") < 1) {
    errors_.push_back("simulator streams binary EU frames only (SET BIN 1, SET EU 1 or 2)");
    return;
  }
  if (IntSetting("TIME") == 3) {
    errors_.push_back("simulator has no PTP time packets (SET TIME 3)");
    return;
  }
  const auto factor = Dsa3217PascalPerUnit(setting("UNITSCAN"));
  if (!factor) {
    errors_.push_back("unit " + setting("UNITSCAN") + " not simulated");
    return;
  }
  unit_pa_ = *factor;
  scanning_ = true;
  scan_start_ = now;
  scan_frames_ = 0;
  ++scans_started_;
}

void Dsa3217Device::EmitFrames(Nanoseconds now) {
  if (!scanning_) return;
  const Nanoseconds step = interval();
  const int eu = IntSetting("EU");
  const int time_mode = IntSetting("TIME");
  const auto fps = static_cast<std::uint64_t>(IntSetting("FPS"));
  for (std::size_t emitted = 0; emitted < options_.max_frames_per_poll; ++emitted) {
    const Nanoseconds t = scan_start_ + step * static_cast<std::int64_t>(scan_frames_ + 1);
    if (t > now) return;
    ++scan_frames_;
    const auto number = static_cast<std::uint32_t>(options_.first_frame_number + scan_frames_ - 1);
    const bool drop = dropped_.contains(number) || (drop_every_ > 0 && number % drop_every_ == 0);
    if (!drop) {
      const std::int64_t t_us = std::chrono::duration_cast<std::chrono::microseconds>(t).count();
      Frame frame;
      frame.frame_number = number;
      frame.type = eu == 2 ? kTypeEuFloatTemp : (time_mode == 0 ? kTypeEu : kTypeEuTime);
      if (signals_ && !sample_.empty()) signals_->Sample(std::chrono::microseconds(t_us), sample_);
      for (std::size_t c = 0; c < static_cast<std::size_t>(kChannels); ++c) {
        const double pa = (c < sample_.size() ? sample_[c] : 0.0) + options_.zero_drift_pa[c] -
                          zero_correction_pa_[c];
        frame.pressure[c] = static_cast<float>(pa / unit_pa_);
        frame.temperature[c] = 25.0F;
      }
      if (frame.type == kTypeEuTime) {
        frame.time_unit = time_mode == 2 ? kTimeUnitMs : kTimeUnitUs;
        frame.time = static_cast<std::uint32_t>(time_mode == 2 ? t_us / 1000 : t_us);
      }
      const auto bytes = EncodeFrame(frame);
      output_.insert(output_.end(), bytes.begin(), bytes.end());
      ++frames_sent_;
    }
    EmitGarbage(number);
    if (fps > 0 && scan_frames_ >= fps) {
      scanning_ = false;
      return;
    }
  }
}

void Dsa3217Device::Poll(Nanoseconds now, std::vector<std::uint8_t>& out) {
  if (!responding_) return;
  if (busy_until_ && now >= *busy_until_) {
    const Nanoseconds done = *busy_until_;
    busy_until_.reset();
    ProcessInput(done);
  }
  EmitFrames(now);
  out.insert(out.end(), output_.begin(), output_.end());
  output_.clear();
}

std::optional<Nanoseconds> Dsa3217Device::NextEventTime() const {
  if (!responding_) return std::nullopt;
  if (!output_.empty()) return last_input_;
  if (busy_until_) return *busy_until_;
  if (scanning_) return scan_start_ + interval() * static_cast<std::int64_t>(scan_frames_ + 1);
  return std::nullopt;
}

void Dsa3217Device::Disconnected(Nanoseconds /*now*/) {
  scanning_ = false;
  input_.clear();
  output_.clear();
  disconnect_ = false;
}

}  // namespace probecal::traverse
