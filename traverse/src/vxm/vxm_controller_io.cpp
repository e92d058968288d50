// Velmex VXM driver: the byte exchange (send, drain, ask-and-parse, resynchronise) and the
// errors it produces, all naming the port. The state machine is in vxm_controller.cpp.
#include <algorithm>
#include <array>

#include "probecal/traverse/vxm_controller.hpp"

namespace probecal::traverse {
namespace {

using SteadyTime = std::chrono::steady_clock;
using vxm::ControllerState;
constexpr std::size_t kReadChunk = 256;
constexpr int kMaxDrainReads = 64;

std::string Ms(Milliseconds t) { return std::to_string(t.count()) + " ms"; }
std::string Quoted(char q) { return std::string("'") + q + "'"; }

}  // namespace

// ---- errors -----------------------------------------------------------------------------------

std::unexpected<Error> VxmController::Fail(ErrorCode code, std::string message) const {
  return std::unexpected(Error{code, std::move(message), port_, 0, -1});
}

void VxmController::UnhomeAll() {
  for (Axis& axis : axes_) axis.homed = false;
}

std::unexpected<Error> VxmController::Lost(ErrorCode code, std::string message) {
  UnhomeAll();
  if (phase_ != Phase::kOffline) phase_ = Phase::kLost;
  active_motor_ = 0;
  direction_ = 0;
  return Fail(code, std::move(message) + " (all motors unhomed)");
}

std::unexpected<Error> VxmController::Garbled(const Error& codec_error) {
  // Drop the rest of the garbage so that the next exchange starts clean (bounded in time).
  const auto until = SteadyTime::now() + options_.resync_limit;
  std::array<std::uint8_t, kReadChunk> buffer{};
  while (SteadyTime::now() < until) {
    auto n = transport_->Read(buffer, options_.resync_quiet);
    if (!n || *n == 0) break;
  }
  transport_->DiscardInput();
  rx_.clear();
  return Lost(ErrorCode::kParse, codec_error.message);
}

// ---- byte exchange ----------------------------------------------------------------------------

Status VxmController::Send(std::string_view line) {
  if (!transport_) return Fail(ErrorCode::kIo, "no transport");
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(line.data());
  clock_->NoteSent(transport_->port(), line.size());
  auto written = transport_->Write(std::span(bytes, line.size()), options_.write_timeout);
  if (!written) {
    clock_->ForgetInFlight(transport_->port());
    return Lost(ErrorCode::kIo,
                "sending \"" + vxm::EscapeBytes(line) + "\": " + written.error().message);
  }
  return {};
}

Result<std::size_t> VxmController::ReadSome(Milliseconds timeout, char query) {
  if (!transport_) return Fail(ErrorCode::kIo, "no transport");
  std::array<std::uint8_t, kReadChunk> buffer{};
  auto n = transport_->Read(buffer, timeout);
  if (!n) {
    const std::string context =
        query != '\0' ? "waiting for the reply to " + Quoted(query) : "reading from the controller";
    return Lost(ErrorCode::kIo, context + ": " + n.error().message);
  }
  rx_.append(reinterpret_cast<const char*>(buffer.data()), *n);
  return *n;
}

Status VxmController::Drain() {
  for (int i = 0; i < kMaxDrainReads; ++i) {
    auto n = ReadSome(Milliseconds::zero(), '\0');
    if (!n) return std::unexpected(n.error());
    if (*n == 0) break;
  }
  vxm::TakeAsync(rx_, events_);
  if (!rx_.empty()) {
    return Garbled(Error{ErrorCode::kParse,
                         "unexpected bytes from the controller: \"" + vxm::EscapeBytes(rx_) + "\"",
                         {},
                         0,
                         -1});
  }
  return {};
}

template <class T, class Take>
Result<T> VxmController::Ask(char query, Take&& take) {
  if (auto drained = Drain(); !drained) return std::unexpected(drained.error());
  if (auto sent = Send(vxm::EncodeCommand(query)); !sent) return std::unexpected(sent.error());
  const auto deadline = SteadyTime::now() + options_.reply_timeout;
  bool settled = false;
  for (;;) {
    Result<std::optional<T>> got = take(settled);
    if (!got) return Garbled(got.error());
    if (got->has_value()) return **got;
    const auto left = std::chrono::duration_cast<Milliseconds>(deadline - SteadyTime::now());
    if (left <= Milliseconds::zero()) {
      std::string message =
          "no reply to " + Quoted(query) + " within " + Ms(options_.reply_timeout);
      if (!rx_.empty()) message += " (incomplete: \"" + vxm::EscapeBytes(rx_) + "\")";
      rx_.clear();
      return Lost(ErrorCode::kIo, std::move(message));
    }
    // A lone '^' or 'O' may be the limit byte itself: wait briefly for what follows.
    const bool ambiguous = query == vxm::kLimitQuery && rx_.size() == 1;
    auto n = ReadSome(ambiguous ? std::min(left, options_.limit_settle) : left, query);
    if (!n) return std::unexpected(n.error());
    if (*n == 0 && ambiguous) settled = true;
  }
}

Result<ControllerState> VxmController::QueryState() {
  return Ask<ControllerState>(vxm::kVerify,
                              [&](bool) { return vxm::TakeStatusReply(rx_, events_); });
}

Result<std::int64_t> VxmController::QueryPosition(int motor) {
  const char query = vxm::PositionQuery(motor);
  return Ask<std::int64_t>(query,
                           [&](bool) { return vxm::TakePositionReply(rx_, query, events_); });
}

Result<std::uint8_t> VxmController::QueryLimits() {
  auto byte = Ask<std::uint8_t>(
      vxm::kLimitQuery, [&](bool settled) { return vxm::TakeLimitReply(rx_, events_, settled); });
  if (byte) {
    vxm::TakeAsync(rx_, events_);
    if (!rx_.empty()) {
      return Garbled(
          Error{ErrorCode::kParse,
                "unexpected bytes after the reply to '?': \"" + vxm::EscapeBytes(rx_) + "\"",
                {},
                0,
                -1});
    }
  }
  return byte;
}

}  // namespace probecal::traverse
