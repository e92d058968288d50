#include "probecal/core/flow_angles.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "probecal/core/units.hpp"

namespace probecal {
namespace {

TEST(FlowAngles, ConeRollRoundTrip) {
  for (double cone = 0.5; cone < 60.0; cone += 3.7) {
    for (double roll = -179.0; roll <= 180.0; roll += 11.3) {
      const ConeRoll cr{units::DegToRad(cone), units::DegToRad(roll)};
      const ConeRoll back = ConeRollFromFlowAngles(FlowAnglesFromConeRoll(cr));
      EXPECT_NEAR(back.cone_rad, cr.cone_rad, 1e-12);
      EXPECT_NEAR(std::remainder(back.roll_rad - cr.roll_rad, 2 * M_PI), 0.0, 1e-12);
    }
  }
}

}  // namespace
}  // namespace probecal
