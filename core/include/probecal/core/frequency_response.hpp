// The dynamic response of a probe's pressure measurement chain (tube + transducer), modelled as a
// second-order system with a pure delay: H(s) = K wn^2 / (s^2 + 2 zeta wn s + wn^2) e^{-s tau}.
// Paper 001 found a slightly underdamped response near 60 Hz. Fitted from a step response
// (step_response_fit.hpp) and stored with the probe.
#pragma once

#include <limits>
#include <string>

namespace probecal {

struct FrequencyResponse {
  double natural_frequency_hz = std::numeric_limits<double>::quiet_NaN();
  double damping_ratio = std::numeric_limits<double>::quiet_NaN();
  double delay_s = std::numeric_limits<double>::quiet_NaN();
  double gain = std::numeric_limits<double>::quiet_NaN();  // steady-state step size / input step
  // One standard deviation of each, from the covariance of the fit.
  double natural_frequency_sigma_hz = std::numeric_limits<double>::quiet_NaN();
  double damping_ratio_sigma = std::numeric_limits<double>::quiet_NaN();
  double delay_sigma_s = std::numeric_limits<double>::quiet_NaN();
  double rms_residual = std::numeric_limits<double>::quiet_NaN();  // in the data's unit
  int samples = 0;
  std::string source;  // the step-response file or "simulator"
};

}  // namespace probecal
