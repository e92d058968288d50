// Judging a processed flight against the truth of a synthetic flight (sim/truth_csv.hpp): wind
// errors at the output times and the error of every recovered clock offset. `flight process
// --json` reports it when the configuration names a truth file, so a user can check a pipeline
// (theirs or ours) on a flight whose answer is known.
#pragma once

#include <string>
#include <vector>

#include "probecal/core/error.hpp"
#include "probecal/core/flight/flight_process.hpp"
#include "probecal/core/sim/truth_csv.hpp"

namespace probecal::flight {

struct ComponentError {
  double rmse = 0.0;
  double bias = 0.0;  // mean(estimate - truth)
};

// A clock offset against the truth clocks (reference clock - stream clock at the same instant,
// which drifts when the clocks run at different rates): at the estimate's centre, and the
// largest error over the output time span.
struct OffsetError {
  std::string stream;
  double found_s = 0.0;
  double true_s = 0.0;
  double error_s = 0.0;
  double uncertainty_s = 0.0;  // the estimate's own 1 sigma at its centre
  double max_error_s = 0.0;    // the largest |error| over the output time span
  double drift_error_ppm = 0.0;
};

struct TruthComparison {
  std::size_t samples = 0;  // output samples inside the truth record with finite values
  ComponentError east, north, up, speed;
  std::vector<OffsetError> offsets;
};

// `skip_edges_s` leaves out the first and last seconds (filter and interpolation edges).
Result<TruthComparison> CompareWithTruth(const WindSeries& wind, const AlignedFlight& aligned,
                                         const sim::TruthFile& truth, double skip_edges_s = 2.0);

}  // namespace probecal::flight
