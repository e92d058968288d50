// Cubic resampling of smooth, slowly sampled streams (autopilot attitude at 50 Hz, GPS velocity at
// 5 Hz, INS at 200 Hz) onto another time base, as paper 001 section 2.5 does before correlating.
//
// The interpolant is a piecewise cubic Hermite with finite-difference slopes: at each knot the
// slope of the parabola through it and its two neighbours (second order on non-uniform times;
// Catmull-Rom on a uniform grid); at an end or next to a gap, the one-sided parabola through the
// knot and its two neighbours on the valid side (the secant when only one). It is C1, and
// it is local: a knot influences only the two intervals next to it, so a bad sample or a gap
// stays where it is and the cost is O(n + m) without a global solve. A natural cubic spline (C2)
// would need a tridiagonal solve per gap-free segment, imposes zero curvature at every segment
// end, and lets each sample ring through the whole segment; C1 is enough for attitude and
// velocity, whose derivatives are not used.
//
// Output is NaN outside [t_in.front(), t_in.back()], inside intervals longer than max_gap_s, and
// in the intervals next to a non-finite input value. Input times must increase strictly.
#pragma once

#include <limits>
#include <span>
#include <vector>

#include "probecal/core/error.hpp"

namespace probecal::signal {

enum class AngleRange {
  kSigned180,  // [-180, 180)
  kZeroTo360,  // [0, 360)
};

struct ResampleOptions {
  // Intervals between input samples longer than this are gaps (NaN inside). +inf: no gaps.
  double max_gap_s = 1.0;
  // For the angle variant: the range the output angles are wrapped into.
  AngleRange angle_range = AngleRange::kSigned180;
  // The caller has checked the input times (finite, increasing) once for many calls on them.
  bool input_times_checked = false;

  [[nodiscard]] Status Validate() const;
};

// Values of x_in(t_in) at t_out. t_out may have any order (increasing is the fast path).
Result<std::vector<double>> ResampleCubic(std::span<const double> t_in,
                                          std::span<const double> x_in,
                                          std::span<const double> t_out,
                                          const ResampleOptions& options = {});
// The same into `out` (out.size() == t_out.size()); no allocation.
Status ResampleCubicInto(std::span<const double> t_in, std::span<const double> x_in,
                         std::span<const double> t_out, const ResampleOptions& options,
                         std::span<double> out);

// Angles in degrees (yaw, roll): unwrapped before interpolation (a step of more than 180 degrees
// between samples is taken as the short way round: 359 -> 1 passes through 0, not 180) and
// wrapped into options.angle_range after. Allocates one unwrapped copy of x_in.
Result<std::vector<double>> ResampleCubicAngleDeg(std::span<const double> t_in,
                                                  std::span<const double> x_in_deg,
                                                  std::span<const double> t_out,
                                                  const ResampleOptions& options = {});

// Unwraps degrees in place (each step taken as the short way round; NaN samples are skipped and
// kept), and wraps one angle into a range.
void UnwrapDegrees(std::span<double> angles_deg);
double WrapDegrees(double angle_deg, AngleRange range);

// Checks that t is finite and strictly increasing; the error names the first bad index.
Status CheckIncreasingTimes(std::span<const double> t, const char* what);

}  // namespace probecal::signal
