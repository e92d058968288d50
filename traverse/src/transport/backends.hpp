// The three Transport backends behind OpenTransport, each opened from an already parsed port
// string. `port` is the full string ("tty:/dev/pts/3") used in every error message.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "probecal/traverse/transport.hpp"

namespace probecal::traverse::detail {

Result<std::unique_ptr<Transport>> OpenSerial(const std::string& port, const std::string& device,
                                              const SerialSettings& settings);
Result<std::unique_ptr<Transport>> OpenTty(const std::string& port, const std::string& device,
                                           const SerialSettings& settings);
Result<std::unique_ptr<Transport>> OpenTcp(const std::string& port, const std::string& host,
                                           std::uint16_t tcp_port, Milliseconds connect_timeout);

}  // namespace probecal::traverse::detail
