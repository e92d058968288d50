// Value types around a calibration: errors, probe description, calibration validation.
#include "probecal/core/probe_calibration.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "hemisphere_probe_model.hpp"
#include "probecal/core/error.hpp"
#include "probecal/core/probe.hpp"

namespace probecal {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(Error, ToStringAndAt) {
  EXPECT_EQ((Error{ErrorCode::kParse, "bad", "a.pcf", 12, -1}).ToString(), "a.pcf:12: bad");
  EXPECT_EQ((Error{ErrorCode::kParse, "bad", "a.pcf", 0, 345}).ToString(), "a.pcf: byte 345: bad");
  EXPECT_EQ((Error{ErrorCode::kParse, "bad", "", 7, -1}).ToString(), "line 7: bad");
  EXPECT_EQ(MakeError(ErrorCode::kIo, "plain").error().ToString(), "plain");
  const Error e = MakeParseError("f.csv", 3, "x").error();
  EXPECT_EQ(e.code, ErrorCode::kParse);
  EXPECT_EQ(e.ToString(), "f.csv:3: x");
  const Error bare = MakeError(ErrorCode::kParse, "m").error();
  EXPECT_EQ(bare.At("x.txt", 5).ToString(), "x.txt:5: m");
  EXPECT_EQ(bare.At("x.txt").ToString(), "x.txt: m");
  const Error placed = MakeParseError("inner.csv", 2, "m").error();
  EXPECT_EQ(placed.At("outer.csv", 9).ToString(), "inner.csv:2: m");
}

TEST(ProbeDescription, ValidatesPortsAndGeometry) {
  ProbeDescription probe;
  EXPECT_TRUE(probe.Validate().has_value());
  probe.ports = PortMap::AeroprobeStandard();
  EXPECT_TRUE(probe.Validate().has_value());
  EXPECT_EQ(probe.ports.body_static, 6);

  ProbeDescription seven = probe;
  seven.hole_count = 7;
  ASSERT_FALSE(seven.Validate().has_value());
  EXPECT_EQ(seven.Validate().error().code, ErrorCode::kUnsupported);

  ProbeDescription shared = probe;
  shared.ports.left = shared.ports.right;
  EXPECT_FALSE(shared.Validate().has_value());
  ProbeDescription out_of_range;
  out_of_range.ports.up = 6;  // no body static: only 1..5
  EXPECT_FALSE(out_of_range.Validate().has_value());
  ProbeDescription static_clash = probe;
  static_clash.ports.body_static = 3;
  EXPECT_FALSE(static_clash.Validate().has_value());
  ProbeDescription bad_tip;
  bad_tip.tip.diameter_m = -0.003;
  EXPECT_FALSE(bad_tip.Validate().has_value());
  bad_tip.tip.diameter_m = 0.003;
  bad_tip.tip.hole_angle_deg = 90.0;
  EXPECT_FALSE(bad_tip.Validate().has_value());
  for (TipShape s :
       {TipShape::kUnknown, TipShape::kHemispherical, TipShape::kConical, TipShape::kFaceted}) {
    auto back = ParseTipShape(ToString(s));
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(*back, s);
  }
  EXPECT_FALSE(ParseTipShape("pyramid").has_value());
}

TEST(ProbeCalibration, NamesParseBack) {
  EXPECT_EQ(OutputName(0), "alpha_deg");
  EXPECT_EQ(OutputName(static_cast<int>(SurfaceOutput::kCpStatic)), "cp_static");
  EXPECT_EQ(OutputName(4), "unknown");
  EXPECT_EQ(*ParseSurfaceMethod("poly"), SurfaceMethod::kPolynomial);
  EXPECT_EQ(*ParseSurfaceMethod("polynomial"), SurfaceMethod::kPolynomial);
  EXPECT_EQ(*ParseSurfaceMethod(ToString(SurfaceMethod::kLocal)), SurfaceMethod::kLocal);
  EXPECT_FALSE(ParseSurfaceMethod("spline").has_value());
  for (SpeedVariable v :
       {SpeedVariable::kMach, SpeedVariable::kReynolds, SpeedVariable::kDynamicPressure}) {
    EXPECT_EQ(*ParseSpeedVariable(ToString(v)), v);
  }
  EXPECT_FALSE(ParseSpeedVariable("speed").has_value());
}

ProbeCalibration TwoSpeeds() {
  const auto pts = testmodel::MakeGridPoints(testmodel::HemisphereProbe(),
                                             CoefficientDefinition::kTreasterYocum, 20.0, 4.0);
  const int orders[] = {3, 3, 2, 2};
  auto a = testmodel::FitPolynomialSpeed(pts, orders, testmodel::StandardConditions(0.2));
  auto b = testmodel::FitPolynomialSpeed(pts, orders, testmodel::StandardConditions(0.1));
  EXPECT_TRUE(a.has_value() && b.has_value());
  ProbeCalibration cal;
  cal.speeds = {*a, *b};
  return cal;
}

TEST(ProbeCalibration, SortSpeedsAndValidate) {
  ProbeCalibration cal = TwoSpeeds();
  EXPECT_FALSE(cal.Validate().has_value());  // descending Mach
  cal.SortSpeeds();
  ASSERT_TRUE(cal.Validate().has_value()) << cal.Validate().error().message;
  EXPECT_DOUBLE_EQ(cal.SpeedValue(cal.speeds[0].conditions), 0.1);
  EXPECT_EQ(cal.speeds[0].Orders(), (std::array<int, kSurfaceOutputCount>{3, 3, 2, 2}));

  cal.speed_variable = SpeedVariable::kDynamicPressure;
  EXPECT_TRUE(cal.Validate().has_value());
  cal.speed_variable = SpeedVariable::kReynolds;  // no Reynolds numbers stored
  EXPECT_FALSE(cal.Validate().has_value());
}

TEST(ProbeCalibration, ValidateRejectsBadValues) {
  ProbeCalibration cal = TwoSpeeds();
  cal.SortSpeeds();
  auto broken = [&](auto mutate) {
    ProbeCalibration c = cal;
    mutate(c);
    return !c.Validate().has_value();
  };
  EXPECT_TRUE(broken([](ProbeCalibration& c) { c.speeds.clear(); }));
  EXPECT_TRUE(broken([](ProbeCalibration& c) { c.min_denominator_fraction = 1.0; }));
  EXPECT_TRUE(broken([](ProbeCalibration& c) { c.cone_margin_deg = -1.0; }));
  EXPECT_TRUE(broken([](ProbeCalibration& c) { c.speeds[1].conditions.mach = 0.1; }));
  EXPECT_TRUE(broken([](ProbeCalibration& c) { c.speeds[0].conditions.density_kg_m3 = 0.0; }));
  EXPECT_TRUE(broken([](ProbeCalibration& c) { c.speeds[0].max_cone_deg = 90.0; }));
  EXPECT_TRUE(broken([](ProbeCalibration& c) { c.speeds[0].surfaces[2].coefficients.pop_back(); }));
  EXPECT_TRUE(broken([](ProbeCalibration& c) { c.speeds[0].surfaces[1].coefficients[0] = kNaN; }));
  EXPECT_TRUE(broken([](ProbeCalibration& c) { c.speeds[0].SetMethod(SurfaceMethod::kLocal); }));
  EXPECT_TRUE(broken([](ProbeCalibration& c) { c.probe.hole_count = 7; }));
  // A single speed needs no speed value.
  EXPECT_FALSE(broken([](ProbeCalibration& c) {
    c.speeds.pop_back();
    c.speeds[0].conditions.mach = kNaN;
  }));
}

}  // namespace
}  // namespace probecal
