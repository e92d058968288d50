// Units of PX4 uORB fields from their name suffixes (ULog itself carries no units). The table is
// deliberately short: only suffixes whose meaning is unambiguous in PX4's message definitions.
#include <array>
#include <string>
#include <string_view>

#include "probecal/core/ulog/ulog_reader.hpp"

namespace probecal::ulog {
namespace {

struct SuffixUnit {
  std::string_view suffix;
  std::string_view unit;
};

// Longer suffixes first where one ends another ("_m_s2" before "_m_s" before "_s"-less "_m").
constexpr std::array<SuffixUnit, 20> kSuffixUnits{{
    {"_m_s2", "m/s^2"},
    {"_m_s", "m/s"},
    {"_rad_s", "rad/s"},
    {"_rad", "rad"},
    {"_deg", "deg"},
    {"_meter", "m"},
    {"_m", "m"},
    {"_hpa", "hPa"},
    {"_pa", "Pa"},
    {"_celsius", "degC"},
    {"_celcius", "degC"},  // PX4's own spelling in
                           // vehicle_air_data /
                           // sensor_combined
    {"_gauss", "gauss"},
    {"_ga", "gauss"},
    {"_usec", "us"},
    {"_us", "us"},
    {"_ms", "ms"},
    {"_hz", "Hz"},
    {"_mah", "mAh"},
    {"_v", "V"},
    {"_a", "A"},
}};

}  // namespace

std::string InferULogUnit(std::string_view field_name) {
  if (const std::size_t dot = field_name.rfind('.'); dot != std::string_view::npos) {
    field_name = field_name.substr(dot + 1);
  }
  if (const std::size_t open = field_name.find('['); open != std::string_view::npos) {
    field_name = field_name.substr(0, open);
  }
  if (field_name == "timestamp" || field_name == "timestamp_sample") return "us";
  for (const auto& entry : kSuffixUnits) {
    if (field_name.size() > entry.suffix.size() && field_name.ends_with(entry.suffix)) {
      return std::string(entry.unit);
    }
  }
  return {};
}

}  // namespace probecal::ulog
