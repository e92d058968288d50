// Serial streamer driver: command/reply exchange and block assembly (see streamer_scanner.hpp).
#include "probecal/traverse/streamer_scanner.hpp"

#include <array>
#include <charconv>
#include <cmath>

#include "block_assembler.hpp"

namespace probecal::traverse {
namespace {

using acquisition_detail::PortError;
using Steady = std::chrono::steady_clock;
using streamer::Event;

std::string CommandName(const streamer::Command& c) {
  std::string text = streamer::FormatCommand(c);
  if (!text.empty() && text.back() == '\n') text.pop_back();
  return text;
}

}  // namespace

struct StreamerScanner::State {
  streamer::StreamDecoder decoder;
  acquisition_detail::BlockAssembler assembler;
  acquisition_detail::CounterUnwrapper sequence;
  std::optional<streamer::PayloadType> payload;
  ScanConfig config;
  bool connected = false;
  bool configured = false;
  bool scanning = false;
  std::array<std::uint8_t, 8192> buffer{};
};

StreamerScanner::StreamerScanner(std::string port, std::shared_ptr<Clock> clock,
                                 StreamerOptions options)
    : port_(std::move(port)),
      clock_(std::move(clock)),
      options_(std::move(options)),
      state_(std::make_unique<State>()) {}

StreamerScanner::StreamerScanner(std::unique_ptr<Transport> transport, std::shared_ptr<Clock> clock,
                                 StreamerOptions options)
    : port_(transport ? transport->port() : std::string()),
      clock_(std::move(clock)),
      options_(std::move(options)),
      transport_(std::move(transport)),
      state_(std::make_unique<State>()) {}

StreamerScanner::~StreamerScanner() {
  if (transport_ && state_->scanning) {
    const std::string stop = streamer::FormatCommand(streamer::Command(streamer::Verb::kStop));
    (void)transport_->Write(
        std::span(reinterpret_cast<const std::uint8_t*>(stop.data()), stop.size()),
        options_.write_timeout);
  }
}

void StreamerScanner::NoteError(const Event& event) {
  auto& d = state_->decoder;
  stats_.crc_errors = d.crc_errors();
  stats_.header_errors = d.header_errors();
  stats_.garbage_bytes = d.garbage_bytes();
  Error e = event.error;
  e.file = port_;
  stats_.last_error = std::move(e);
}

Result<streamer::Reply> StreamerScanner::Transact(const streamer::Command& command,
                                                  bool keep_frames) {
  if (!transport_) return PortError(port_, ErrorCode::kIo, "not connected");
  auto& st = *state_;
  const std::string text = streamer::FormatCommand(command);
  clock_->NoteSent(port_, text.size());
  auto written =
      transport_->Write(std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()),
                        options_.write_timeout);
  if (!written) {
    clock_->ForgetInFlight(port_);
    return std::unexpected(written.error());
  }
  const auto deadline = Steady::now() + options_.reply_timeout;
  while (true) {
    while (auto event = st.decoder.Next()) {
      switch (event->kind) {
        case Event::Kind::kFrame:
          if (keep_frames) {
            if (auto ok = HandleFrame(event->frame); !ok) return std::unexpected(ok.error());
          }
          break;
        case Event::Kind::kError:
          NoteError(*event);
          break;
        case Event::Kind::kLine: {
          auto reply = streamer::ParseReply(event->line);
          if (!reply) {
            ++stats_.ignored_lines;
            break;
          }
          if (!reply->ok) {
            return PortError(port_, ErrorCode::kIo,
                             "'" + CommandName(command) + "' refused: ERR " + reply->text);
          }
          return *reply;
        }
      }
    }
    const auto now = Steady::now();
    if (now >= deadline) {
      return PortError(port_, ErrorCode::kIo,
                       "no reply to '" + CommandName(command) + "' within " +
                           std::to_string(options_.reply_timeout.count()) + " ms");
    }
    auto n = transport_->Read(st.buffer, std::chrono::ceil<Milliseconds>(deadline - now));
    if (!n) return std::unexpected(n.error());
    st.decoder.Append(std::span(st.buffer.data(), *n));
  }
}

Status StreamerScanner::Connect() {
  if (!transport_) {
    auto t = OpenTransport(port_, options_.serial);
    if (!t) return std::unexpected(t.error());
    transport_ = std::move(*t);
  }
  *state_ = State{};
  transport_->DiscardInput();
  if (auto r = Transact(streamer::Command(streamer::Verb::kStop), false); !r)
    return std::unexpected(r.error());
  auto id = Transact(streamer::Command(streamer::Verb::kIdQuery), false);
  if (!id) return std::unexpected(id.error());
  auto identity = streamer::ParseIdentity(id->text);
  if (!identity) return PortError(port_, ErrorCode::kIo, identity.error().message);
  identity_ = *identity;
  state_->connected = true;
  return {};
}

Status StreamerScanner::Configure(const ScanConfig& config) {
  auto& st = *state_;
  if (!st.connected) return PortError(port_, ErrorCode::kInvalidArgument, "not connected");
  if (st.scanning) return PortError(port_, ErrorCode::kInvalidArgument, "stop the scan first");
  if (auto ok = config.Validate(); !ok) return ok;
  if (config.averaging != 1) {
    return MakeError(ErrorCode::kUnsupported, "streamer: no device-side averaging (use 1)");
  }
  if (config.channels.size() > static_cast<std::size_t>(streamer::kMaxChannels)) {
    return MakeError(ErrorCode::kInvalidArgument, "streamer: more than 64 channels");
  }
  for (int c : config.channels) {
    if (c >= identity_.channels) {
      return MakeError(ErrorCode::kInvalidArgument, "streamer: channel " + std::to_string(c) +
                                                        " outside 0.." +
                                                        std::to_string(identity_.channels - 1));
    }
  }
  if (config.rate_hz > identity_.max_rate_hz) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "streamer: " + streamer::FormatNumber(config.rate_hz) +
                         " Hz above the device's " + streamer::FormatNumber(identity_.max_rate_hz) +
                         " Hz");
  }
  auto rate = Transact(streamer::Command(streamer::Verb::kRate, config.rate_hz), false);
  if (!rate) return std::unexpected(rate.error());
  double actual = config.rate_hz;
  if (!rate->text.empty()) {
    const auto [ptr, ec] =
        std::from_chars(rate->text.data(), rate->text.data() + rate->text.size(), actual);
    if (ec != std::errc() || !(actual > 0.0) || !std::isfinite(actual)) {
      return PortError(port_, ErrorCode::kIo, "RATE answered '" + rate->text + "'");
    }
  }
  auto channels =
      Transact(streamer::Command(streamer::Verb::kChannels, 0.0, config.channels), false);
  if (!channels) return std::unexpected(channels.error());
  rate_hz_ = actual;
  st.config = config;
  st.assembler.Configure(config.channels.size(), config.block_frames, actual,
                         ScanQuantity::kPressurePa, options_.saturation_limit);
  st.configured = true;
  return {};
}

Status StreamerScanner::Start() {
  auto& st = *state_;
  if (!st.configured) return PortError(port_, ErrorCode::kInvalidArgument, "not configured");
  if (st.scanning) return {};
  transport_->DiscardInput();
  st.decoder.Clear();
  st.assembler.Reset();
  st.sequence.Reset();
  st.payload.reset();
  st.scanning = true;  // frames that follow the OK closely go into the first block
  if (auto r = Transact(streamer::Command(streamer::Verb::kStart), true); !r) {
    st.scanning = false;
    return std::unexpected(r.error());
  }
  return {};
}

Status StreamerScanner::Stop() {
  auto& st = *state_;
  if (!st.connected) return {};
  st.scanning = false;
  if (auto r = Transact(streamer::Command(streamer::Verb::kStop), false); !r)
    return std::unexpected(r.error());
  return {};
}

Status StreamerScanner::HandleFrame(const streamer::Frame& frame) {
  auto& st = *state_;
  ++stats_.frames;
  if (frame.values.size() != st.config.channels.size()) {
    return PortError(port_, ErrorCode::kIo,
                     "frame " + std::to_string(frame.sequence) + " has " +
                         std::to_string(frame.values.size()) + " values, " +
                         std::to_string(st.config.channels.size()) + " channels configured");
  }
  if (!st.payload) {
    st.payload = frame.type;
    st.assembler.SetQuantity(streamer::QuantityOf(frame.type));
  } else if (*st.payload != frame.type) {
    return PortError(port_, ErrorCode::kIo, "payload type changed during the scan");
  }
  const std::int64_t index = st.sequence.Next(frame.sequence);
  auto added = st.assembler.Add(index, static_cast<double>(frame.time_us) * 1e-6, frame.values);
  if (!added) return PortError(port_, added.error().code, added.error().message);
  return {};
}

Result<PressureBlock> StreamerScanner::ReadBlock(std::chrono::milliseconds timeout) {
  auto& st = *state_;
  if (!st.scanning) return PortError(port_, ErrorCode::kInvalidArgument, "not scanning");
  const auto deadline = Steady::now() + timeout;
  const Nanoseconds interval = FromSeconds(1.0 / rate_hz_);
  acquisition_detail::FrameReadStep step;
  step.poll = options_.frame_poll;
  while (true) {
    while (!st.assembler.complete()) {
      auto event = st.decoder.Next();
      if (!event) break;
      if (event->kind == Event::Kind::kFrame) {
        if (auto ok = HandleFrame(event->frame); !ok) return std::unexpected(ok.error());
      } else if (event->kind == Event::Kind::kError) {
        NoteError(*event);
      } else {
        ++stats_.ignored_lines;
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
    st.decoder.Append(std::span(st.buffer.data(), *n));
  }
}

Status StreamerScanner::ZeroCalibration() {
  return PortError(port_, ErrorCode::kUnsupported, "the serial streamer has no zero calibration");
}

}  // namespace probecal::traverse
