// Options of OpenTransport beyond the serial line settings (an addition to transport.hpp, which
// stays as it is): how long a tcp: connection may take to be established. Drivers that talk to
// Ethernet devices pass these through from their own options.
#pragma once

#include <memory>
#include <string_view>

#include "probecal/traverse/transport.hpp"

namespace probecal::traverse {

inline constexpr Milliseconds kDefaultConnectTimeout{2000};

struct TransportOptions {
  // tcp: only. Real time allowed for connect() to complete (name resolution is not bounded;
  // use numeric addresses where that matters).
  Milliseconds connect_timeout = kDefaultConnectTimeout;
};

// As OpenTransport(port, settings), with the options above.
Result<std::unique_ptr<Transport>> OpenTransport(std::string_view port,
                                                 const SerialSettings& settings,
                                                 const TransportOptions& options);

}  // namespace probecal::traverse
