// Scanivalve DSA3217 driver: command/reply handling and block assembly over a tcp: Transport
// (see dsa3217_scanner.hpp).
#include "probecal/traverse/dsa3217_scanner.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>

#include "block_assembler.hpp"
#include "probecal/traverse/transport_options.hpp"

namespace probecal::traverse {
namespace {

using acquisition_detail::PortError;
using Clock_ = std::chrono::steady_clock;
using dsa3217::Packet;

std::string Upper(std::string_view s) {
  std::string out;
  for (char c : s) {
    if (!std::isspace(static_cast<unsigned char>(c))) {
      out.push_back(static_cast<char>(std::toupper(static_cast<unsigned char>(c))));
    }
  }
  return out;
}

// Setting values compare as integers when both are integers ("01" == "1"), else as text.
bool SameValue(std::string_view a, std::string_view b) {
  const std::string ua = Upper(a);
  const std::string ub = Upper(b);
  long long ia = 0;
  long long ib = 0;
  const auto ra = std::from_chars(ua.data(), ua.data() + ua.size(), ia);
  const auto rb = std::from_chars(ub.data(), ub.data() + ub.size(), ib);
  if (ra.ec == std::errc() && rb.ec == std::errc() && ra.ptr == ua.data() + ua.size() &&
      rb.ptr == ub.data() + ub.size()) {
    return ia == ib;
  }
  return ua == ub;
}

std::string Cmd(dsa3217::Verb verb, std::string group = {}) {
  return dsa3217::FormatCommand(dsa3217::Command(verb, std::move(group)));
}

std::string_view StripLineEnd(std::string_view s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == '\n')) s.remove_suffix(1);
  return s;
}

}  // namespace

struct Dsa3217Scanner::State {
  dsa3217::StreamSplitter splitter;
  acquisition_detail::BlockAssembler assembler;
  acquisition_detail::CounterUnwrapper frame_counter;
  acquisition_detail::CounterUnwrapper time_counter;
  std::optional<std::int64_t> frame_base;
  ScanConfig config;
  bool connected = false;
  bool configured = false;
  bool scanning = false;
  std::array<std::uint8_t, 16384> buffer{};
  std::vector<double> values;
};

Dsa3217Scanner::Dsa3217Scanner(std::string port, std::shared_ptr<Clock> clock,
                               Dsa3217Options options)
    : port_(std::move(port)),
      clock_(std::move(clock)),
      options_(std::move(options)),
      state_(std::make_unique<State>()) {}

Dsa3217Scanner::Dsa3217Scanner(std::unique_ptr<Transport> transport, std::shared_ptr<Clock> clock,
                               Dsa3217Options options)
    : port_(transport ? transport->port() : std::string()),
      clock_(std::move(clock)),
      options_(std::move(options)),
      transport_(std::move(transport)),
      state_(std::make_unique<State>()) {}

Dsa3217Scanner::~Dsa3217Scanner() {
  if (transport_ && state_->scanning) (void)Send(Cmd(dsa3217::Verb::kStop));
}

Status Dsa3217Scanner::Send(std::string_view text) {
  if (!transport_) return PortError(port_, ErrorCode::kIo, "not connected");
  const auto* data = reinterpret_cast<const std::uint8_t*>(text.data());
  clock_->NoteSent(port_, text.size());
  auto written = transport_->Write(std::span(data, text.size()), options_.write_timeout);
  if (!written) clock_->ForgetInFlight(port_);
  return written;
}

Status Dsa3217Scanner::Request(std::string_view text) {
  if (transport_) transport_->DiscardInput();
  state_->splitter.Clear();
  return Send(text);
}

void Dsa3217Scanner::NoteGarbage(const Packet& packet) {
  ++stats_.garbage_runs;
  stats_.garbage_bytes += packet.bytes.size();
  Error e = packet.error;
  e.file = port_;
  stats_.last_garbage = std::move(e);
}

Result<std::string> Dsa3217Scanner::ReadLine(Milliseconds timeout, bool skip_settings,
                                             Nanoseconds idle_advance, Nanoseconds max_advance) {
  const auto deadline = Clock_::now() + timeout;
  auto& st = *state_;
  acquisition_detail::FrameReadStep step{options_.frame_poll, idle_advance, max_advance};
  while (true) {
    while (auto packet = st.splitter.Next()) {
      switch (packet->kind) {
        case Packet::Kind::kLine:
          if (skip_settings && dsa3217::ParseSettingLine(packet->line)) {
            ++stats_.ignored_lines;  // left over from a LIST
            break;
          }
          return std::move(packet->line);
        case Packet::Kind::kBinary:
          ++stats_.ignored_packets;
          break;
        case Packet::Kind::kGarbage:
          NoteGarbage(*packet);
          break;
      }
    }
    auto n = acquisition_detail::ReadFrameBytes(*transport_, *clock_, st.buffer, deadline, step);
    if (!n) return std::unexpected(n.error());
    if (*n == 0) {
      return PortError(port_, ErrorCode::kIo,
                       "no reply within " + std::to_string(timeout.count()) + " ms");
    }
    st.splitter.Append(std::span(st.buffer.data(), *n));
  }
}

Result<std::vector<dsa3217::Setting>> Dsa3217Scanner::ReadSettings(
    std::span<const std::string_view> wanted, Milliseconds timeout) {
  const auto deadline = Clock_::now() + timeout;
  std::vector<dsa3217::Setting> found;
  auto missing = [&] {
    for (auto name : wanted) {
      if (std::ranges::none_of(found, [&](const auto& s) { return s.name == name; })) return true;
    }
    return false;
  };
  while (missing()) {
    const auto left =
        std::max(Milliseconds{0}, std::chrono::ceil<Milliseconds>(deadline - Clock_::now()));
    auto line = ReadLine(left, false);
    if (!line) return std::unexpected(line.error());
    auto setting = dsa3217::ParseSettingLine(*line);
    if (!setting) {
      ++stats_.ignored_lines;
      continue;
    }
    setting->value = std::string(StripLineEnd(setting->value));
    found.push_back(std::move(*setting));
  }
  return found;
}

Status Dsa3217Scanner::Drain(Milliseconds quiet) {
  const auto deadline = Clock_::now() + options_.reply_timeout + quiet;
  transport_->DiscardInput();
  while (true) {
    auto n = transport_->Read(state_->buffer, quiet);
    if (!n) return std::unexpected(n.error());
    if (*n == 0) break;
    if (Clock_::now() >= deadline) {
      return PortError(port_, ErrorCode::kIo, "module still sends data after STOP");
    }
  }
  state_->splitter.Clear();
  return {};
}

Status Dsa3217Scanner::Connect() {
  auto& st = *state_;
  if (!transport_) {
    TransportOptions topts;
    topts.connect_timeout = options_.connect_timeout;
    auto t = OpenTransport(port_, SerialSettings{}, topts);
    if (!t) return std::unexpected(t.error());
    transport_ = std::move(*t);
  }
  st = State{};
  if (auto ok = Send(Cmd(dsa3217::Verb::kStop)); !ok) return ok;
  if (auto ok = Drain(options_.stop_drain); !ok) return ok;
  if (auto ok = Request(Cmd(dsa3217::Verb::kVersion)); !ok) return ok;
  auto version = ReadLine(options_.reply_timeout, true);
  if (!version) {
    Error e = version.error();
    e.message = "no answer to VERSION (" + e.message + ")";
    return std::unexpected(e);
  }
  std::string_view v = *version;
  if (v.starts_with("VERSION")) v.remove_prefix(7);
  while (!v.empty() && v.front() == ' ') v.remove_prefix(1);
  version_ = std::string(v);
  if (auto ok = Request(Cmd(dsa3217::Verb::kList, "I")); !ok) return ok;
  constexpr std::array<std::string_view, 1> kModel = {"MODEL"};
  auto ident = ReadSettings(kModel, options_.reply_timeout);
  if (!ident) {
    Error e = ident.error();
    e.message = "LIST I gave no MODEL (" + e.message + ")";
    return std::unexpected(e);
  }
  for (const auto& s : *ident) {
    if (s.name == "MODEL") module_model_ = s.value;
  }
  if (module_model_.find("3217") == std::string::npos &&
      module_model_.find("3218") == std::string::npos) {
    return PortError(port_, ErrorCode::kUnsupported,
                     "module reports MODEL " + module_model_ + ", not a DSA3217/3218");
  }
  st.connected = true;
  return {};
}

Status Dsa3217Scanner::Configure(const ScanConfig& config) {
  auto& st = *state_;
  if (!st.connected) return PortError(port_, ErrorCode::kInvalidArgument, "not connected");
  if (st.scanning) return PortError(port_, ErrorCode::kInvalidArgument, "stop the scan first");
  if (auto ok = config.Validate(); !ok) return ok;
  for (int c : config.channels) {
    if (c >= dsa3217::kChannels) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "DSA3217: channel " + std::to_string(c) + " outside 0..15");
    }
  }
  auto timing = dsa3217::ChooseTiming(config.rate_hz, config.averaging);
  if (!timing) return std::unexpected(timing.error());
  const std::array<dsa3217::Setting, 8> settings = {{
      {"EU", "1"},
      {"BIN", "1"},
      {"TIME", std::to_string(dsa3217::kTimeUnitUs)},
      {"UNITSCAN", "PA"},
      {"XSCANTRIG", "0"},
      {"FPS", "0"},
      {"AVG", std::to_string(timing->average)},
      {"PERIOD", std::to_string(timing->period_us)},
  }};
  for (const auto& s : settings) {
    if (auto ok = Send(dsa3217::FormatSet(s.name, s.value)); !ok) return ok;
  }
  if (options_.verify_settings) {
    if (auto ok = Request(Cmd(dsa3217::Verb::kList, "S")); !ok) return ok;
    auto listed = ReadSettings(kDsa3217VerifiedSettings, options_.reply_timeout);
    if (!listed) {
      Error e = listed.error();
      e.message = "LIST S incomplete after configuring (" + e.message + ")";
      return std::unexpected(e);
    }
    for (const auto& want : settings) {
      for (const auto& got : *listed) {
        if (got.name == want.name && !SameValue(got.value, want.value)) {
          return PortError(port_, ErrorCode::kIo,
                           "module kept " + got.name + " " + got.value + " after SET " + want.name +
                               " " + want.value);
        }
      }
    }
  }
  timing_ = *timing;
  st.config = config;
  st.values.assign(config.channels.size(), 0.0);
  st.assembler.Configure(config.channels.size(), config.block_frames, timing->rate_hz(),
                         ScanQuantity::kPressurePa, options_.saturation_limit_pa);
  st.configured = true;
  return {};
}

Status Dsa3217Scanner::Start() {
  auto& st = *state_;
  if (!st.configured) return PortError(port_, ErrorCode::kInvalidArgument, "not configured");
  if (st.scanning) return {};
  transport_->DiscardInput();
  st.splitter.Clear();
  st.assembler.Reset();
  st.frame_counter.Reset();
  st.time_counter.Reset();
  st.frame_base.reset();
  if (auto ok = Send(Cmd(dsa3217::Verb::kScan)); !ok) return ok;
  st.scanning = true;
  return {};
}

Status Dsa3217Scanner::Stop() {
  auto& st = *state_;
  if (!st.connected) return {};
  if (auto ok = Send(Cmd(dsa3217::Verb::kStop)); !ok) return ok;
  st.scanning = false;
  return Drain(options_.stop_drain);
}

Status Dsa3217Scanner::HandleFrame(const dsa3217::Frame& frame) {
  auto& st = *state_;
  ++stats_.frames;
  const std::int64_t counter = st.frame_counter.Next(frame.frame_number);
  if (!st.frame_base) {
    st.frame_base = std::min<std::int64_t>(counter, options_.first_frame_number);
  }
  const std::int64_t index = counter - *st.frame_base;
  double device_time = static_cast<double>(index) / timing_->rate_hz();
  if (frame.time_unit == dsa3217::kTimeUnitUs || frame.time_unit == dsa3217::kTimeUnitMs) {
    const double unit = frame.time_unit == dsa3217::kTimeUnitUs ? 1e-6 : 1e-3;
    device_time = static_cast<double>(st.time_counter.Next(frame.time)) * unit;
  }
  for (std::size_t i = 0; i < st.config.channels.size(); ++i) {
    st.values[i] = frame.pressure[static_cast<std::size_t>(st.config.channels[i])];
  }
  auto added = st.assembler.Add(index, device_time, st.values);
  if (!added) return PortError(port_, added.error().code, added.error().message);
  return {};
}

Result<PressureBlock> Dsa3217Scanner::ReadBlock(std::chrono::milliseconds timeout) {
  auto& st = *state_;
  if (!st.scanning) return PortError(port_, ErrorCode::kInvalidArgument, "not scanning");
  const auto deadline = Clock_::now() + timeout;
  const Nanoseconds interval =
      std::chrono::microseconds(dsa3217::FrameIntervalUs(timing_->period_us, timing_->average));
  // In virtual time the clock is advanced by exactly the time the missing frames of this block
  // take, so a block always ends at the same virtual time however the threads were scheduled
  // (runs with one seed are reproducible); beyond that only one frame interval per empty poll.
  acquisition_detail::FrameReadStep step;
  step.poll = options_.frame_poll;
  step.advance_budget = interval * static_cast<std::int64_t>(st.assembler.missing_in_block());
  step.fallback_advance = interval;
  while (true) {
    while (!st.assembler.complete()) {
      auto packet = st.splitter.Next();
      if (!packet) break;
      if (packet->kind == Packet::Kind::kLine) {
        ++stats_.ignored_lines;
      } else if (packet->kind == Packet::Kind::kGarbage) {
        NoteGarbage(*packet);
      } else if (packet->type == dsa3217::kTypeEu || packet->type == dsa3217::kTypeEuTime ||
                 packet->type == dsa3217::kTypeEuFloatTemp) {
        auto frame = dsa3217::DecodeFrame(packet->bytes);
        if (!frame) return PortError(port_, frame.error().code, frame.error().message);
        if (auto ok = HandleFrame(*frame); !ok) return std::unexpected(ok.error());
      } else {
        ++stats_.ignored_packets;
      }
    }
    if (st.assembler.complete()) return st.assembler.Take(clock_->Now());
    step.idle_advance = interval * static_cast<std::int64_t>(st.assembler.missing_in_block());
    auto n = acquisition_detail::ReadFrameBytes(*transport_, *clock_, st.buffer, deadline, step);
    if (!n) return std::unexpected(n.error());
    if (*n == 0) {
      return PortError(port_, ErrorCode::kIo,
                       "no complete block within " + std::to_string(timeout.count()) + " ms (" +
                           std::to_string(st.assembler.frames()) + " of " +
                           std::to_string(st.config.block_frames) + " frames)");
    }
    st.splitter.Append(std::span(st.buffer.data(), *n));
  }
}

Status Dsa3217Scanner::ZeroCalibration() {
  auto& st = *state_;
  if (!st.connected) return PortError(port_, ErrorCode::kInvalidArgument, "not connected");
  if (st.scanning) {
    return PortError(port_, ErrorCode::kInvalidArgument, "stop the scan before CALZ");
  }
  if (auto ok = Send(Cmd(dsa3217::Verb::kCalz)); !ok) return ok;
  clock_->SleepFor(options_.zero_wait);
  if (auto ok = Request(Cmd(dsa3217::Verb::kVersion)); !ok) return ok;
  // On a virtual clock the module may have seen CALZ only after the clock moved on; keep moving
  // it (in tenths of the wait, by another zero_wait at most) until the module answers.
  auto line = ReadLine(options_.reply_timeout, true, options_.zero_wait / 10, options_.zero_wait);
  if (!line) {
    Error e = line.error();
    e.message = "no answer after CALZ (" + e.message + ")";
    return std::unexpected(e);
  }
  return {};
}

}  // namespace probecal::traverse
