#include "probecal/traverse/motion_controller.hpp"

#include <cmath>

namespace probecal::traverse {

Status MotorSettings::Validate() const {
  if (motor < 1 || motor > 4) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "motor " + std::to_string(motor) + " outside 1..4");
  }
  if (!(speed_steps_s > 0.0 && std::isfinite(speed_steps_s))) {
    return MakeError(ErrorCode::kInvalidArgument, "motor speed must be > 0 steps/s");
  }
  if (!(accel_steps_s2 > 0.0 && std::isfinite(accel_steps_s2))) {
    return MakeError(ErrorCode::kInvalidArgument, "motor acceleration must be > 0 steps/s^2");
  }
  return {};
}

}  // namespace probecal::traverse
