// Monte Carlo uncertainty of a calibration (issue #4, "Uncertainty"): zero input uncertainty
// gives exactly zero, the spread scales linearly with the transducer accuracy, point scatter adds
// to it, and the map round-trips through the calibration file.
#include "probecal/calibration/calibration_uncertainty.hpp"

#include <gtest/gtest.h>

#include "probecal/calibration/calibration_file.hpp"
#include "probecal/calibration/pcf_reader.hpp"

namespace probecal::calibration {
namespace {

struct Inputs {
  ProbeDescription probe;
  std::vector<SpeedData> speeds;
};

Inputs Load() {
  auto pcf = ReadPcfFile(std::string(PROBECAL_TEST_DATA_DIR) +
                         "/calibration/aeroprobe-nasa-16328/16328-11/16328-11_M150.csv");
  EXPECT_TRUE(pcf);
  Inputs in;
  in.probe = ProbeFromPcf(*pcf);
  in.speeds.push_back(SpeedDataFromPcf(*pcf, in.probe.ports));
  return in;
}

FitOptions Order5() {
  FitOptions o;
  o.method = SurfaceMethod::kPolynomial;
  o.order = 5;  // fixed, so the spread is the surfaces' response to the pressures alone
  return o;
}

TEST(CalibrationUncertainty, ZeroInputUncertaintyGivesZero) {
  const Inputs in = Load();
  UncertaintyOptions u;
  u.draws = 5;
  u.transducer_sigma_pa = 0.0;
  auto map = PropagateCalibrationUncertainty(in.probe, in.speeds, {}, Order5(), u);
  ASSERT_TRUE(map) << map.error().ToString();
  EXPECT_EQ(map->points.size(), 95U);  // the validation points
  EXPECT_EQ(map->max_sigma_alpha_deg, 0.0);
  EXPECT_EQ(map->max_sigma_speed_rel, 0.0);
}

TEST(CalibrationUncertainty, ScalesWithTransducerAccuracyAndPointScatter) {
  const Inputs in = Load();
  UncertaintyOptions u;
  u.draws = 60;
  u.transducer_sigma_pa = 1.0;
  auto one = PropagateCalibrationUncertainty(in.probe, in.speeds, {}, Order5(), u);
  u.transducer_sigma_pa = 2.0;
  auto two = PropagateCalibrationUncertainty(in.probe, in.speeds, {}, Order5(), u);
  ASSERT_TRUE(one && two);
  // q is about 1600 Pa: 1 Pa on 490 points averages to a few thousandths of a degree.
  EXPECT_GT(one->median_sigma_alpha_deg, 1e-4);
  EXPECT_LT(one->median_sigma_alpha_deg, 0.02);
  EXPECT_NEAR(two->median_sigma_alpha_deg / one->median_sigma_alpha_deg, 2.0, 0.3);
  EXPECT_NEAR(two->median_sigma_beta_deg / one->median_sigma_beta_deg, 2.0, 0.3);
  EXPECT_NEAR(two->median_sigma_speed_rel / one->median_sigma_speed_rel, 2.0, 0.3);
  // Point scatter of 1 Pa on top of 1 Pa accuracy: sqrt(2) more.
  std::vector<std::vector<PointScatter>> scatter(1);
  scatter[0].assign(in.speeds[0].fit.size(), PointScatter{1, 1, 1, 1, 1, 1});
  u.transducer_sigma_pa = 1.0;
  auto both = PropagateCalibrationUncertainty(in.probe, in.speeds, scatter, Order5(), u);
  ASSERT_TRUE(both);
  EXPECT_NEAR(both->median_sigma_alpha_deg / one->median_sigma_alpha_deg, std::sqrt(2.0), 0.25);
  u.draws = 2;
  EXPECT_FALSE(PropagateCalibrationUncertainty(in.probe, in.speeds, {}, Order5(), u));
}

TEST(CalibrationUncertainty, RoundTripsThroughTheCalibrationFile) {
  const Inputs in = Load();
  auto fit = FitProbeCalibration(in.probe, in.speeds, Order5());
  ASSERT_TRUE(fit);
  CalibrationDocument doc = MakeDocument(*fit, {});
  UncertaintyOptions u;
  u.draws = 8;
  auto map = PropagateCalibrationUncertainty(in.probe, in.speeds, {}, Order5(), u);
  ASSERT_TRUE(map);
  doc.uncertainty = *map;
  const std::string text = WriteCalibrationJson(doc);
  auto back = ParseCalibrationJson(text, "mem");
  ASSERT_TRUE(back) << back.error().ToString();
  ASSERT_TRUE(back->uncertainty);
  EXPECT_EQ(back->uncertainty->points.size(), map->points.size());
  EXPECT_EQ(WriteCalibrationJson(*back), text);
}

}  // namespace
}  // namespace probecal::calibration
