// A calibration sweep plan (JSON schema "probecal.sweep-plan", version 1; docs/sweep-plan.md):
// the grid (pitch/yaw ranges and steps in stage degrees, or cone/roll rings in flow angles), the
// point order, the settle and dwell policies (fixed, or until steady / adaptive on the standard
// error of the coefficients), repeats and a reverse pass, the drift re-visit of (0, 0), held-out
// validation points, the tunnel-speed stability rule and the zero readings. Expand() turns it into
// the ordered list of points a runner visits; Preview() estimates points, duration and travel.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "probecal/calibration/sweep_point.hpp"
#include "probecal/core/error.hpp"
#include "probecal/traverse/pitch_yaw_traverse.hpp"
#include "probecal/traverse/traverse_kinematics.hpp"

namespace probecal::calibration {

struct AngleRange {
  double from_deg = 0.0;
  double to_deg = 0.0;
  double step_deg = 1.0;
  [[nodiscard]] std::vector<double> Values() const;  // from..to inclusive (within step/1000)
};

struct SweepGrid {
  enum class Kind { kPitchYaw, kConeRoll };
  Kind kind = Kind::kPitchYaw;
  AngleRange pitch{-15.0, 15.0, 1.0};  // paper 001: -15..15 deg
  AngleRange yaw{-18.0, 18.0, 1.0};    // paper 001: -18..18 deg
  std::vector<double> cone_deg;        // cone/roll rings (cone 0 is one point)
  double roll_step_deg = 30.0;
};

enum class PointOrder { kSerpentine, kRaster };

struct SettlePolicy {
  enum class Mode { kFixed, kSteady };
  Mode mode = Mode::kFixed;
  double time_s = 1.0;  // fixed: the wait; steady: the minimum wait
  // Steady: windows of window_s until the mean of every hole pressure changes by less than
  // tolerance_fraction * q between consecutive windows, at most max_s.
  double window_s = 0.25;
  double tolerance_fraction = 0.001;
  double max_s = 10.0;
};

struct DwellPolicy {
  enum class Mode { kFixed, kAdaptive };
  Mode mode = Mode::kFixed;
  double time_s = 5.0;  // fixed; paper 001: 5 s per point
  // Adaptive: sample in chunks until the standard error of the mean of Cp_yaw and Cp_pitch
  // (autocorrelation accounted for) is below target_sem, between min_s and max_s.
  double target_sem = 5e-4;
  double min_s = 0.5;
  double max_s = 10.0;
  double chunk_s = 0.5;
};

struct TunnelRule {
  std::optional<double> target_q_pa;  // empty: steady about its own median
  double tolerance_fraction = 0.005;  // "within 0.5 %"
  int window = 7;                     // of the last 7 readings ...
  int required = 5;                   // ... more than 4 within tolerance
  double reading_s = 0.5;             // each reading averages this long
  double timeout_s = 120.0;
};

struct ZeroPolicy {
  bool before = true;
  bool after = false;
  double time_s = 2.0;
};

struct SweepPlan {
  std::string name;
  SweepGrid grid;
  PointOrder order = PointOrder::kSerpentine;
  bool yaw_outer = true;  // the slow axis of the scan
  SettlePolicy settle;
  DwellPolicy dwell;
  int repeats = 0;                      // extra forward passes
  bool reverse_pass = false;            // one pass in reverse order after the forward pass(es)
  int reference_every = 0;              // re-visit (0, 0) after every N points (0: never)
  std::optional<SweepGrid> validation;  // measured after the passes, never fitted
  TunnelRule tunnel;
  ZeroPolicy zero;

  [[nodiscard]] Status Validate() const;
};

struct PlannedPoint {
  int index = 0;
  int pass = 0;
  PointKind kind = PointKind::kGrid;
  double pitch_deg = 0.0;  // stage angles
  double yaw_deg = 0.0;
};

Result<SweepPlan> ParseSweepPlan(std::string_view bytes, std::string_view source);
Result<SweepPlan> ReadSweepPlan(const std::filesystem::path& path);
std::string WriteSweepPlan(const SweepPlan& plan);

// The visiting order. Cone/roll points are converted to stage angles with `kinematics`.
Result<std::vector<PlannedPoint>> ExpandPlan(const SweepPlan& plan,
                                             const traverse::TraverseKinematics& kinematics);

// ExpandPlan, then every point checked against the rig's soft limits before anything moves:
// a point the stage cannot reach is an error naming it (issue 17: a -90..90 plan on a +-16 deg
// rig measured one point, then failed with a --resume that could never succeed).
Result<std::vector<PlannedPoint>> ExpandPlanForRig(const SweepPlan& plan,
                                                   const traverse::TraverseConfig& traverse);

struct AxisMotion {
  double speed_deg_s = 6.0;
  double accel_deg_s2 = 30.0;
};

struct SweepPreview {
  int points = 0;  // all, including references and validation
  int grid_points = 0;
  int reference_points = 0;
  int validation_points = 0;
  double pitch_travel_deg = 0.0;
  double yaw_travel_deg = 0.0;
  double estimated_s = 0.0;  // moves (trapezoidal profiles, axes one after the other) + settle
                             // + dwell (adaptive: between min and max, estimated at the mean)
};

SweepPreview Preview(const SweepPlan& plan, const std::vector<PlannedPoint>& points,
                     const AxisMotion& pitch, const AxisMotion& yaw);

}  // namespace probecal::calibration
