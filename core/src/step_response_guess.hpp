// Initial guesses for the step-response fit, read off the record without any fitting: levels
// before and after the step (medians), the noise (second differences), 10/50/90 % crossings and
// the first peak. Private to probecal::core; used by step_response_fit.cpp.
#pragma once

#include <span>
#include <vector>

#include "probecal/core/error.hpp"
#include "probecal/core/step_response_fit.hpp"

namespace probecal::step_guess {

struct StepGuess {
  std::vector<StepResponseParams> starts;  // the preferred one first
  double noise = 0.0;                      // white-noise sigma estimate, data unit
  double sample_rate_hz = 0.0;             // 1 / median sample interval
  double onset_s = 0.0;                    // estimated response onset (time base of the record)
};

// Robust sigma of white noise from second differences (1.4826 MAD / sqrt 6).
double NoiseSigma(std::span<const double> y);

// Samples must already be validated (finite, strictly increasing time, enough of them).
// Errors (kInvalidArgument): no detectable step, no samples before the step.
Result<StepGuess> GuessStepParameters(std::span<const double> t, std::span<const double> y,
                                      const StepFitOptions& options);

}  // namespace probecal::step_guess
