// A calibration of the hemisphere model probe, judged on the held-out half-step grid: the
// synthetic flight relies on it being much better than the wind accuracy it checks.
#include "probecal/calibration/model_calibration.hpp"

#include <gtest/gtest.h>

#include "probecal/core/potential_flow_probe.hpp"

namespace probecal::calibration {
namespace {

TEST(ModelCalibration, HemisphereProbeIsCalibratedToHundredthsOfADegree) {
  const HemisphereProbeModel hemisphere;
  const HolePressureModel model = [&](double a, double b, double q) {
    return hemisphere.PressuresDeg(a, b, q, 0.0);
  };
  ModelCalibrationOptions o;
  o.max_angle_deg = 20.0;
  o.step_deg = 2.5;
  o.speeds_m_s = {15.0, 22.0};
  auto fit = CalibrateProbeModel(model, o);
  ASSERT_TRUE(fit) << fit.error().ToString();
  EXPECT_EQ(fit->calibration.speeds.size(), 2u);
  EXPECT_GT(fit->n_validation, 200u);
  EXPECT_LT(fit->validation.alpha_deg.rmse, 0.02);
  EXPECT_LT(fit->validation.beta_deg.rmse, 0.02);
  EXPECT_LT(fit->validation.q_rel.rmse, 1e-3);
}

TEST(ModelCalibration, OptionsAreValidated) {
  ModelCalibrationOptions o;
  o.speeds_m_s.clear();
  EXPECT_FALSE(CalibrateProbeModel([](double, double, double) { return HolePressures{}; }, o));
  o = {};
  o.step_deg = 0.0;
  EXPECT_FALSE(o.Validate());
  EXPECT_FALSE(CalibrateProbeModel(nullptr, ModelCalibrationOptions{}));
}

}  // namespace
}  // namespace probecal::calibration
