// BufferedReader: terminator- and length-framed reads with one total deadline per call. The
// deadline is measured on std::chrono::steady_clock, not on the rig's Clock, because Transport
// timeouts are real time (a device answers in real time even when the test clock is virtual).
#include <algorithm>
#include <chrono>

#include "fd_io.hpp"

namespace probecal::traverse {
namespace {

using SteadyTime = std::chrono::steady_clock;

constexpr std::size_t kReadChunk = 4096;
constexpr int kMaxAvailableRounds = 64;

std::string Ms(Milliseconds t) { return std::to_string(t.count()) + " ms"; }

}  // namespace

Status BufferedReader::Fill(Milliseconds timeout) {
  std::uint8_t chunk[kReadChunk];
  auto got = transport_->Read(chunk, timeout);
  if (!got) return std::unexpected(got.error());
  buffer_.insert(buffer_.end(), chunk, chunk + *got);
  return {};
}

Result<std::string> BufferedReader::ReadUntil(std::string_view terminators, Milliseconds timeout,
                                              std::size_t max_length) {
  const std::string& port = transport_->port();
  if (terminators.empty()) {
    return detail::PortError(port, "ReadUntil needs at least one terminator",
                             ErrorCode::kInvalidArgument);
  }
  const auto deadline = SteadyTime::now() + std::max(timeout, Milliseconds{0});
  std::size_t searched = 0;  // bytes already known to hold no terminator
  // After the deadline, bytes that are already there are still taken (without waiting); the
  // call gives up once a read brings nothing. max_length bounds this for a streaming device.
  bool progressed = true;
  for (;;) {
    const auto begin = buffer_.begin() + static_cast<std::ptrdiff_t>(searched);
    const auto found = std::find_first_of(
        begin, buffer_.end(), terminators.begin(), terminators.end(),
        [](std::uint8_t byte, char t) { return byte == static_cast<std::uint8_t>(t); });
    if (found != buffer_.end()) {
      const auto length = static_cast<std::size_t>(found - buffer_.begin());
      std::string line(buffer_.begin(), found);
      buffer_.erase(buffer_.begin(), found + 1);
      if (length > max_length) {
        return detail::PortError(
            port, "reply longer than " + std::to_string(max_length) + " bytes without terminator");
      }
      return line;
    }
    searched = buffer_.size();
    if (buffer_.size() > max_length) {
      buffer_.clear();  // the rest of an overlong reply is garbage for the next call too
      return detail::PortError(
          port, "reply longer than " + std::to_string(max_length) + " bytes without terminator");
    }
    const Milliseconds left = detail::Remaining(deadline);
    if (left.count() == 0 && !progressed) {
      if (buffer_.empty()) return detail::PortError(port, "no reply within " + Ms(timeout));
      return detail::PortError(port, "no complete reply within " + Ms(timeout) + " (" +
                                         std::to_string(buffer_.size()) +
                                         " bytes without terminator)");
    }
    const std::size_t before = buffer_.size();
    if (auto filled = Fill(left); !filled) return std::unexpected(filled.error());
    progressed = buffer_.size() > before;
  }
}

Result<std::vector<std::uint8_t>> BufferedReader::ReadExactly(std::size_t n, Milliseconds timeout) {
  const auto deadline = SteadyTime::now() + std::max(timeout, Milliseconds{0});
  bool progressed = true;  // as in ReadUntil: what is already there is taken after the deadline
  while (buffer_.size() < n) {
    const Milliseconds left = detail::Remaining(deadline);
    if (left.count() == 0 && !progressed) {
      const std::string& port = transport_->port();
      if (buffer_.empty()) return detail::PortError(port, "no reply within " + Ms(timeout));
      return detail::PortError(port, "only " + std::to_string(buffer_.size()) + " of " +
                                         std::to_string(n) + " bytes within " + Ms(timeout));
    }
    const std::size_t before = buffer_.size();
    if (auto filled = Fill(left); !filled) return std::unexpected(filled.error());
    progressed = buffer_.size() > before;
  }
  std::vector<std::uint8_t> out(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(n));
  buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(n));
  return out;
}

Result<std::vector<std::uint8_t>> BufferedReader::ReadAvailable(Milliseconds timeout) {
  // Wait only when nothing is buffered yet; then take whatever else is already there.
  // Bounded, so a device that streams without pause cannot keep this call going; an error
  // (disconnect) after some bytes is left for the next call, these bytes are handed out first.
  Milliseconds wait = buffer_.empty() ? timeout : Milliseconds{0};
  for (int round = 0; round < kMaxAvailableRounds; ++round) {
    const std::size_t before = buffer_.size();
    if (auto filled = Fill(wait); !filled) {
      if (buffer_.empty()) return std::unexpected(filled.error());
      break;
    }
    if (buffer_.size() == before) break;
    wait = Milliseconds{0};
  }
  std::vector<std::uint8_t> out;
  out.swap(buffer_);
  return out;
}

void BufferedReader::Discard() {
  buffer_.clear();
  transport_->DiscardInput();
}

}  // namespace probecal::traverse
