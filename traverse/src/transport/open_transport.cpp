// Port strings: "serial:<device>", "tty:<device>", "tcp:<host>:<port>" (IPv6 hosts in
// brackets: "tcp:[::1]:23"). Anything else is a kInvalidArgument error naming the string.
#include <algorithm>
#include <array>
#include <charconv>
#include <string>

#include "backends.hpp"
#include "fd_io.hpp"
#include "probecal/traverse/transport_options.hpp"

namespace probecal::traverse {
namespace {

constexpr std::array kStandardBauds = {1200,  1800,   2400,   4800,   9600,   19200,  38400,
                                       57600, 115200, 230400, 460800, 500000, 576000, 921600};

constexpr const char* kPortGrammar = "expected serial:<device>, tty:<device> or tcp:<host>:<port>";

std::unexpected<Error> Malformed(const std::string& port, const std::string& why) {
  if (port.empty()) {
    return detail::PortError(port, "empty port string (" + std::string(kPortGrammar) + ")",
                             ErrorCode::kInvalidArgument);
  }
  return detail::PortError(port, why + " (" + kPortGrammar + ")", ErrorCode::kInvalidArgument);
}

Result<std::unique_ptr<Transport>> OpenTcpString(const std::string& port, std::string_view rest,
                                                 const TransportOptions& options) {
  const auto colon = rest.rfind(':');
  if (colon == std::string_view::npos) return Malformed(port, "tcp port string has no ':<port>'");
  std::string_view host = rest.substr(0, colon);
  const std::string_view number = rest.substr(colon + 1);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') {
    host = host.substr(1, host.size() - 2);
  } else if (host.find(':') != std::string_view::npos) {
    return Malformed(port, "IPv6 host must be written in brackets, e.g. tcp:[::1]:23");
  }
  if (host.empty()) return Malformed(port, "tcp port string has an empty host");
  unsigned value = 0;
  const auto [end, ec] = std::from_chars(number.data(), number.data() + number.size(), value);
  if (number.empty() || ec != std::errc{} || end != number.data() + number.size() || value == 0 ||
      value > 65535) {
    return Malformed(port, "tcp port number must be 1..65535");
  }
  if (options.connect_timeout < Milliseconds{0}) {
    return detail::PortError(port, "connect timeout must be >= 0 ms", ErrorCode::kInvalidArgument);
  }
  return detail::OpenTcp(port, std::string(host), static_cast<std::uint16_t>(value),
                         options.connect_timeout);
}

}  // namespace

Status SerialSettings::Validate() const {
  if (std::find(kStandardBauds.begin(), kStandardBauds.end(), baud) == kStandardBauds.end()) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "baud " + std::to_string(baud) + " is not a standard rate (1200..921600)");
  }
  if (data_bits < 5 || data_bits > 8) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "data bits " + std::to_string(data_bits) + " outside 5..8");
  }
  if (parity != 'N' && parity != 'E' && parity != 'O') {
    return MakeError(ErrorCode::kInvalidArgument,
                     std::string("parity '") + parity + "' is not N, E or O");
  }
  if (stop_bits != 1 && stop_bits != 2) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "stop bits " + std::to_string(stop_bits) + " is not 1 or 2");
  }
  return {};
}

Status CheckPortName(std::string_view port) {
  const std::string name(port);
  const auto colon = port.find(':');
  if (colon == std::string_view::npos) return Malformed(name, "no transport scheme");
  const std::string_view scheme = port.substr(0, colon);
  const std::string_view rest = port.substr(colon + 1);
  if (scheme != "serial" && scheme != "tty" && scheme != "tcp") {
    return Malformed(name, "unknown transport scheme '" + std::string(scheme) + "'");
  }
  if (rest.empty()) return Malformed(name, "nothing after '" + std::string(scheme) + ":'");
  return {};
}

Result<std::unique_ptr<Transport>> OpenTransport(std::string_view port,
                                                 const SerialSettings& settings) {
  return OpenTransport(port, settings, TransportOptions{});
}

Result<std::unique_ptr<Transport>> OpenTransport(std::string_view port,
                                                 const SerialSettings& settings,
                                                 const TransportOptions& options) {
  const std::string name(port);
  const auto colon = port.find(':');
  if (colon == std::string_view::npos) return Malformed(name, "no transport scheme");
  const std::string_view scheme = port.substr(0, colon);
  const std::string_view rest = port.substr(colon + 1);
  if (scheme == "tcp") return OpenTcpString(name, rest, options);
  if (scheme != "serial" && scheme != "tty") {
    return Malformed(name, "unknown transport scheme '" + std::string(scheme) + "'");
  }
  if (rest.empty()) return Malformed(name, "no device after '" + std::string(scheme) + ":'");
  if (auto valid = settings.Validate(); !valid) {
    return std::unexpected(valid.error().At(name));
  }
  if (scheme == "serial") return detail::OpenSerial(name, std::string(rest), settings);
  return detail::OpenTty(name, std::string(rest), settings);
}

}  // namespace probecal::traverse
