#include "probecal/core/probe.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace probecal {

PortMap PortMap::AeroprobeStandard() {
  PortMap map;
  map.centre = 1;
  map.right = 2;
  map.left = 3;
  map.down = 4;
  map.up = 5;
  map.body_static = 6;
  return map;
}

Status ProbeDescription::Validate() const {
  if (hole_count != 5) {
    return MakeError(ErrorCode::kUnsupported,
                     "probe '" + serial + "': " + std::to_string(hole_count) +
                         "-hole probes are not supported (five-hole only)");
  }
  std::array<int, 5> holes = {ports.centre, ports.right, ports.left, ports.down, ports.up};
  const int highest = hole_count + (ports.body_static ? 1 : 0);
  for (int h : holes) {
    if (h < 1 || h > highest) {
      return MakeError(ErrorCode::kInvalidArgument, "probe '" + serial + "': port number " +
                                                        std::to_string(h) + " outside 1.." +
                                                        std::to_string(highest));
    }
  }
  std::ranges::sort(holes);
  if (std::ranges::adjacent_find(holes) != holes.end()) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "probe '" + serial + "': two roles share one port number");
  }
  if (ports.body_static && std::ranges::binary_search(holes, *ports.body_static)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "probe '" + serial + "': body static port reuses a hole number");
  }
  if (tip.diameter_m && !(*tip.diameter_m > 0.0 && std::isfinite(*tip.diameter_m))) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "probe '" + serial + "': tip diameter must be > 0");
  }
  for (const auto& angle : {tip.cone_half_angle_deg, tip.hole_angle_deg}) {
    if (angle && !(*angle > 0.0 && *angle < 90.0)) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "probe '" + serial + "': tip angles must lie in (0, 90) deg");
    }
  }
  return {};
}

std::string_view ToString(TipShape shape) {
  switch (shape) {
    case TipShape::kHemispherical:
      return "hemispherical";
    case TipShape::kConical:
      return "conical";
    case TipShape::kFaceted:
      return "faceted";
    case TipShape::kUnknown:
      break;
  }
  return "unknown";
}

Result<TipShape> ParseTipShape(std::string_view text) {
  for (TipShape s :
       {TipShape::kUnknown, TipShape::kHemispherical, TipShape::kConical, TipShape::kFaceted}) {
    if (ToString(s) == text) return s;
  }
  return MakeError(ErrorCode::kParse, "unknown tip shape '" + std::string(text) + "'");
}

}  // namespace probecal
