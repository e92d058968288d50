// GrblController: the exchange with Grbl — lines in and out, push messages (alarms, resets,
// feedback) noted whatever the driver is waiting for, status polls and soft resets.
#include <algorithm>

#include "probecal/traverse/grbl_controller.hpp"

namespace probecal::traverse {

using grbl::MachineState;

namespace {

constexpr std::size_t kMaxLine = 256;

std::string Ms(Milliseconds t) { return std::to_string(t.count()) + " ms"; }

std::string Quote(std::string_view command) {
  while (!command.empty() && (command.back() == '\n' || command.back() == '\r')) {
    command.remove_suffix(1);
  }
  return "'" + grbl::Printable(command) + "'";
}

}  // namespace

std::unexpected<Error> GrblController::Fail(ErrorCode code, const std::string& message) const {
  return std::unexpected(Error{code, message, std::string(port()), 0, -1});
}

std::unexpected<Error> GrblController::LinkFailure(const Error& error) {
  Unhome();  // whatever was sent last may or may not have been executed
  resync_ = true;
  if (error.code == ErrorCode::kIo && error.message.find("disconnected") != std::string::npos) {
    state_ = GrblLinkState::kDisconnected;
  }
  return std::unexpected(error.At(std::string(port())));
}

Status GrblController::Write(std::string_view bytes) {
  if (resync_) {
    transport_->DiscardInput();
    input_.clear();
    resync_ = false;
  }
  clock_->NoteSent(transport_->port(), bytes.size());
  auto written = transport_->Write(
      {reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()}, options_.reply_timeout);
  if (!written) {
    clock_->ForgetInFlight(transport_->port());
    return LinkFailure(written.error());
  }
  return {};
}

Result<std::optional<std::string>> GrblController::ReadLine(Clk::time_point deadline) {
  while (true) {
    const std::size_t end = input_.find('\n');
    if (end != std::string::npos) {
      std::string line = input_.substr(0, end);
      input_.erase(0, end + 1);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.empty()) continue;
      return line;
    }
    if (input_.size() > kMaxLine) {
      const std::string bytes = input_;
      input_.clear();
      Unhome();
      resync_ = true;
      return Fail(ErrorCode::kParse, "unintelligible bytes from Grbl (no line end within " +
                                         std::to_string(kMaxLine) + " bytes): '" +
                                         grbl::Printable(bytes) + "'");
    }
    const auto left = std::chrono::duration_cast<Milliseconds>(deadline - Clk::now());
    std::array<std::uint8_t, 512> buffer{};
    auto n = transport_->Read(buffer, std::max(left, Milliseconds{0}));
    if (!n) return LinkFailure(n.error());
    if (*n == 0) return std::nullopt;  // the time ran out (Transport::Read)
    input_.append(reinterpret_cast<const char*>(buffer.data()), *n);
  }
}

Result<grbl::Message> GrblController::ReadMessage(std::string_view what, Milliseconds timeout) {
  auto line = ReadLine(Clk::now() + timeout);
  if (!line) return std::unexpected(line.error());
  if (!*line) {
    Unhome();
    resync_ = true;
    return Fail(ErrorCode::kIo, "no reply to " + std::string(what) + " within " + Ms(timeout));
  }
  auto message = grbl::ParseLine(**line);
  if (!message) {
    Unhome();
    resync_ = true;
    return Fail(ErrorCode::kParse,
                "unintelligible reply to " + std::string(what) + ": " + message.error().message);
  }
  Note(*message);
  return message;
}

Status GrblController::Drain(Milliseconds wait) {
  if (resync_) {
    transport_->DiscardInput();
    input_.clear();
    resync_ = false;
  }
  auto deadline = Clk::now() + wait;
  while (true) {
    auto line = ReadLine(deadline);
    if (!line) return std::unexpected(line.error());
    if (!*line) return {};
    auto message = grbl::ParseLine(**line);
    if (!message) {
      Unhome();
      resync_ = true;
      return Fail(ErrorCode::kParse,
                  "unintelligible message from Grbl: " + message.error().message);
    }
    Note(*message);
    deadline = Clk::now();  // take what is there, wait no more
  }
}

void GrblController::Note(const grbl::Message& message) {
  if (const auto* alarm = std::get_if<grbl::AlarmMessage>(&message)) {
    alarm_code_ = alarm->code;
    if (grbl::AlarmLosesPosition(alarm->code)) Unhome();
    state_ =
        grbl::AlarmNeedsReset(alarm->code) ? GrblLinkState::kResetRequired : GrblLinkState::kAlarm;
    stall_position_.reset();
  } else if (const auto* welcome = std::get_if<grbl::WelcomeMessage>(&message)) {
    if (expect_welcome_) {
      expect_welcome_ = false;
    } else {
      reset_seen_ = true;  // e-stop, power cycle, watchdog: the step count means nothing now
      Unhome();
    }
    version_ = welcome->version;
    work_offset_.reset();
    stall_position_.reset();
    const bool in_alarm =
        state_ == GrblLinkState::kAlarm || state_ == GrblLinkState::kResetRequired;
    state_ = in_alarm ? GrblLinkState::kAlarm : GrblLinkState::kReady;  // Grbl keeps its alarm
  } else if (const auto* feedback = std::get_if<grbl::FeedbackMessage>(&message)) {
    if (feedback->type != "MSG") return;
    if (feedback->text == grbl::kMsgResetToContinue) {
      state_ = GrblLinkState::kResetRequired;
    } else if (feedback->text == grbl::kMsgAlarmLock &&
               (state_ == GrblLinkState::kReady || state_ == GrblLinkState::kMoving)) {
      state_ = GrblLinkState::kAlarm;  // follows a welcome; a $H sent since then is running
    }
  } else if (const auto* setting = std::get_if<grbl::SettingLine>(&message)) {
    settings_[setting->number] = setting->value;
  } else if (std::holds_alternative<grbl::OkReply>(message)) {
    if (state_ == GrblLinkState::kHoming) {  // $H answers when the cycle is complete
      homed_.fill(true);
      origin_pending_ = true;
      alarm_code_ = 0;
      reset_seen_ = false;
      state_ = GrblLinkState::kReady;
    }
  } else if (const auto* error = std::get_if<grbl::ErrorReply>(&message)) {
    if (state_ == GrblLinkState::kHoming) {
      homing_error_ = "'$H' refused: error:" + std::to_string(error->code) + " (" +
                      grbl::ErrorText(error->code) + ")";
      state_ = alarm_code_ != 0 ? GrblLinkState::kAlarm : GrblLinkState::kReady;
    }
  }
}

Status GrblController::Command(const std::string& line) {
  const std::string what = Quote(line);
  if (auto ok = Write(line); !ok) return ok;
  while (true) {
    auto message = ReadMessage(what, options_.reply_timeout);
    if (!message) return std::unexpected(message.error());
    if (std::holds_alternative<grbl::OkReply>(*message)) return {};
    if (const auto* error = std::get_if<grbl::ErrorReply>(&*message)) {
      return Fail(ErrorCode::kIo, what + " refused: error:" + std::to_string(error->code) + " (" +
                                      grbl::ErrorText(error->code) + ")");
    }
    if (std::holds_alternative<grbl::AlarmMessage>(*message) &&
        state_ == GrblLinkState::kResetRequired) {
      return Fail(ErrorCode::kIo, what + " interrupted by " + AlarmDescription());
    }
    if (std::holds_alternative<grbl::WelcomeMessage>(*message)) {
      return Fail(ErrorCode::kIo, "the controller reset while " + what + " was pending");
    }
  }
}

Result<std::optional<grbl::StatusReport>> GrblController::PollStatus() {
  const std::string query(1, static_cast<char>(grbl::kStatusQuery));
  if (auto ok = Write(query); !ok) return std::unexpected(ok.error());
  bool asked_again = false;
  while (true) {
    auto message = ReadMessage("'?'", options_.reply_timeout);
    if (!message) return std::unexpected(message.error());
    if (auto* report = std::get_if<grbl::StatusReport>(&*message)) return std::move(*report);
    if (state_ == GrblLinkState::kResetRequired) return std::nullopt;  // '?' goes unanswered
    if (std::holds_alternative<grbl::WelcomeMessage>(*message) && !asked_again) {
      asked_again = true;  // a reset clears a pending status query
      if (auto ok = Write(query); !ok) return std::unexpected(ok.error());
    }
  }
}

Status GrblController::SoftReset(bool keeps_position) {
  expect_welcome_ = true;
  const std::string reset(1, static_cast<char>(grbl::kSoftReset));
  if (auto ok = Write(reset); !ok) {
    expect_welcome_ = false;
    return ok;
  }
  while (expect_welcome_) {
    auto message = ReadMessage("soft reset (0x18)", options_.reply_timeout);
    if (!message) {
      expect_welcome_ = false;
      return std::unexpected(message.error());
    }
  }
  if (!keeps_position) Unhome();
  stall_position_.reset();
  return {};
}

}  // namespace probecal::traverse
