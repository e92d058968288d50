// Private to the probe store: SHA-256 (FIPS 180-4) of a byte string, as lower-case hex. Used to
// recognise a rig configuration stored before and a wind-tunnel file imported before; core has
// no hash and the app's QCryptographicHash is not available below the app.
#pragma once

#include <string>
#include <string_view>

namespace probecal::calibration::store {

std::string Sha256Hex(std::string_view bytes);

}  // namespace probecal::calibration::store
