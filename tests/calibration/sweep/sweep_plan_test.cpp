// Sweep plans (issue #4): reading with field-path errors, expansion order (serpentine, repeats,
// reverse pass, drift re-visits, validation points, cone/roll rings) and the preview.
#include <gtest/gtest.h>

#include <cmath>

#include "probecal/calibration/sweep_plan.hpp"

namespace probecal::calibration {
namespace {

const std::string kPlans = std::string(PROBECAL_SOURCE_DIR) + "/resources/plans/";

std::string Plan(const std::string& body) {
  return R"({"schema": "probecal.sweep-plan", "schema_version": 1, )" + body + "}";
}

TEST(SweepPlan, BundledPlansReadAndRoundTrip) {
  for (const char* name : {"paper001-pitch-yaw.json", "demo-coarse.json"}) {
    auto plan = ReadSweepPlan(kPlans + name);
    ASSERT_TRUE(plan) << plan.error().ToString();
    auto again = ParseSweepPlan(WriteSweepPlan(*plan), "again");
    ASSERT_TRUE(again) << again.error().ToString();
    EXPECT_EQ(WriteSweepPlan(*again), WriteSweepPlan(*plan));
  }
}

TEST(SweepPlan, Paper001GridHas31x37PointsAndAPreview) {
  auto plan = ReadSweepPlan(kPlans + "paper001-pitch-yaw.json");
  ASSERT_TRUE(plan);
  auto points = ExpandPlan(*plan, traverse::TraverseKinematics{});
  ASSERT_TRUE(points);
  const SweepPreview p = Preview(*plan, *points, {6.0, 30.0}, {6.0, 30.0});
  EXPECT_EQ(p.grid_points, 31 * 37);
  EXPECT_EQ(p.validation_points, 10 * 12);
  EXPECT_EQ(p.reference_points, (31 * 37 + 49) / 50);
  // Serpentine with yaw outer: pitch runs up, then down; yaw steps by 1 deg per row.
  EXPECT_DOUBLE_EQ((*points)[1].pitch_deg, -15.0);  // [0] is the first reference
  EXPECT_DOUBLE_EQ((*points)[31].pitch_deg, 15.0);
  EXPECT_DOUBLE_EQ((*points)[32].pitch_deg, 15.0);
  EXPECT_DOUBLE_EQ((*points)[32].yaw_deg, -17.0);
  // At least the dwell and settle of every point: (5 + 1) s x points.
  EXPECT_GT(p.estimated_s, 6.0 * p.points);
  EXPECT_LT(p.estimated_s, 7.0 * p.points + 60.0);
  EXPECT_GT(p.pitch_travel_deg, 30.0 * 36);
  for (int i = 0; i < p.points; ++i) EXPECT_EQ((*points)[i].index, i);
}

TEST(SweepPlan, RepeatsReversePassAndReferences) {
  auto plan = ParseSweepPlan(Plan(R"("grid": {"pitch_deg": {"from": 0, "to": 2, "step": 1},
      "yaw_deg": {"from": 0, "to": 1, "step": 1}}, "order": "raster", "repeats": 1,
      "reverse_pass": true, "reference_every": 4)"),
                             "p");
  ASSERT_TRUE(plan) << plan.error().ToString();
  auto points = ExpandPlan(*plan, traverse::TraverseKinematics{});
  ASSERT_TRUE(points);
  int grid = 0, refs = 0;
  for (const auto& p : *points) {
    grid += p.kind == PointKind::kGrid;
    refs += p.kind == PointKind::kReference;
  }
  EXPECT_EQ(grid, 18);
  EXPECT_EQ(refs, 5);                 // before points 1, 5, 9, 13, 17
  EXPECT_EQ(points->back().pass, 1);  // the reverse pass ends where the forward began
  EXPECT_DOUBLE_EQ(points->back().pitch_deg, 0.0);
  EXPECT_DOUBLE_EQ(points->back().yaw_deg, 0.0);
}

TEST(SweepPlan, ConeRollRingsGoThroughTheKinematics) {
  auto plan =
      ParseSweepPlan(Plan(R"("grid": {"cone_deg": [0, 10, 20], "roll_step_deg": 45})"), "p");
  ASSERT_TRUE(plan) << plan.error().ToString();
  traverse::TraverseKinematics kin;
  kin.pitch_zero_deg = 1.0;
  auto points = ExpandPlan(*plan, kin);
  ASSERT_TRUE(points);
  ASSERT_EQ(points->size(), 1U + 8U + 8U);
  // Cone 0 is the probe pointing upstream: the stage zero offsets.
  EXPECT_NEAR((*points)[0].pitch_deg, 1.0, 1e-12);
  EXPECT_NEAR((*points)[0].yaw_deg, 0.0, 1e-12);
  for (std::size_t i = 1; i < points->size(); ++i) {
    const FlowAngles f = kin.FlowFromStage({(*points)[i].pitch_deg, (*points)[i].yaw_deg});
    const double cone = std::acos(std::cos(f.alpha_rad) * std::cos(f.beta_rad));  // approx check
    EXPECT_NEAR(cone * 180.0 / M_PI, i <= 8 ? 10.0 : 20.0, 0.6);
  }
}

TEST(SweepPlan, MistakesNameTheField) {
  struct Case {
    std::string body, where;
  };
  const Case cases[] = {
      {R"("grid": {"pitch_deg": {"from": 0, "to": 2, "step": 0}, "yaw_deg": {"from": 0, "to": 1, "step": 1}})",
       "pitch_deg"},
      {R"("grid": {"pitch_deg": {"from": 0, "to": 2, "stp": 1}, "yaw_deg": {"from": 0, "to": 1, "step": 1}})",
       "grid.pitch_deg.stp"},
      {R"("grid": {"pitch_deg": {"from": 0, "to": 2, "step": 1}})",
       "grid: missing member 'yaw_deg'"},
      {R"("grid": {"cone_deg": [0, 10]}, "dwell": {"mode": "sometimes"})", "dwell.mode"},
      {R"("grid": {"cone_deg": [0, 10]}, "tunnel": {"window": 3, "required": 5})", "tunnel"},
      {R"("grid": {"cone_deg": [0, 10]}, "colour": 1)", "colour"},
      {R"("grid": {"cone_deg": [0, 10]}, "dwell": {"mode": "adaptive", "min_s": 5, "max_s": 1})",
       "dwell"},
  };
  for (const Case& c : cases) {
    auto plan = ParseSweepPlan(Plan(c.body), "plan.json");
    ASSERT_FALSE(plan) << c.body;
    EXPECT_NE(plan.error().ToString().find("plan.json"), std::string::npos)
        << plan.error().ToString();
    EXPECT_NE(plan.error().ToString().find(c.where), std::string::npos) << plan.error().ToString();
  }
  EXPECT_FALSE(ParseSweepPlan("{", "plan.json"));
  EXPECT_FALSE(ParseSweepPlan(R"({"schema": "probecal.rig", "schema_version": 1})", "plan.json"));
}

}  // namespace
}  // namespace probecal::calibration
