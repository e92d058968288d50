// Small order statistics used by validation reports and surveys.
#pragma once

#include <span>

namespace probecal::stats {

// Linear interpolation between order statistics (the "type 7" definition used by numpy and R).
// NaN for an empty input. p in [0, 1].
double Percentile(std::span<const double> values, double p);
double Median(std::span<const double> values);
double RootMeanSquare(std::span<const double> values);

}  // namespace probecal::stats
