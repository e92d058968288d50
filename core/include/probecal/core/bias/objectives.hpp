// The objectives of paper 000's correction, on the wind of a segment (bias_problem.hpp):
//   Eqs. 12-14  delta = (<U>|+ - <U>|-)^2 + (<V>|+ - <V>|-)^2, the means conditioned on the sign
//               of one component of the aircraft's ground velocity (the axis that splits the
//               segment best, reported)
//   Eq. 15      delta = var(U) + var(V), for trajectories with few direction changes
//   Eq. 16      <W>, minimised in magnitude (REFERENCE: the paper writes <W>)
// and one of ours, for dt: the variance of the horizontal wind high-passed above ~1-3 Hz, where the
// aircraft's own motion dominates and the flow's variance is small (issue 6: the plain variance
// is biased in dt when the airframe follows slow gusts). NaN samples are left out everywhere.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "probecal/core/bias/bias_problem.hpp"

namespace probecal::bias {

// Which samples are "+" (1), "-" (0) or left out (2: the component is under 1 m/s).
struct Conditioning {
  std::string axis;  // "east" or "north": the aircraft velocity component conditioned on
  std::vector<std::uint8_t> side;
  std::size_t positive = 0, negative = 0;
};

// The axis with the larger smaller side (ties: east).
Conditioning ChooseConditioning(std::span<const double> aircraft_east,
                                std::span<const double> aircraft_north);

// Eqs. 12-14 and the two differences; NaN when a side has no valid sample.
struct ConditionedMeans {
  double delta_u = 0.0, delta_v = 0.0;
  [[nodiscard]] double objective() const { return delta_u * delta_u + delta_v * delta_v; }
};
ConditionedMeans ConditionedObjective(const SegmentWind& wind, const Conditioning& c);

// The standard error of mean(x | "+") - mean(x | "-") (one of Eq. 14's differences) from disjoint
// time batches of at least `min_batch` samples and two cycles of the sides: each batch's own
// difference. Air that varies slower than an orbit (eddies larger than the circle, the levels of
// a stepped flight) moves both sides' means together and cancels in the difference; the sides'
// standard errors added in quadrature counted it twice. NaN with fewer than 4 batches that hold
// both sides.
double ConditionedDifferenceStandardError(std::span<const double> x, const Conditioning& c,
                                          std::size_t min_batch);

double VarianceObjective(const SegmentWind& wind);  // Eq. 15
double MeanVertical(const SegmentWind& wind);       // <W> of Eq. 16

// x minus its centred triangular running mean (two boxcars of `window` samples), NaN-aware
// (means over the valid samples of the window); NaN where x is NaN.
void HighPass(std::span<const double> x, std::size_t window, std::vector<double>& out);

// var(HP(U)) + var(HP(V)) with the high-pass of ~`cutoff_hz` at `rate_hz`, edges of one window
// left out. `scratch` keeps the buffers between calls.
struct HighPassScratch {
  std::vector<double> east, north;
};
double HighPassVariance(const SegmentWind& wind, double rate_hz, double cutoff_hz,
                        HighPassScratch& scratch);
// The boxcar length HighPass uses for a cutoff (samples, >= 3).
std::size_t HighPassWindow(double rate_hz, double cutoff_hz);

// HighPass for cutoff_hz > 0; x minus its mean (over the valid samples) for cutoff_hz == 0.
void FilterForDeltaT(std::span<const double> x, double rate_hz, double cutoff_hz,
                     std::vector<double>& out);
// The edge left out after FilterForDeltaT (one window; none for the mean).
std::size_t FilterEdge(double rate_hz, double cutoff_hz);

}  // namespace probecal::bias
