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
  // Added with the step-response fit: the fitted step (data unit), its sigma, the gain's sigma and
  // the -3 dB frequency of |H| implied by natural_frequency_hz and damping_ratio.
  double step_size = std::numeric_limits<double>::quiet_NaN();
  double step_size_sigma = std::numeric_limits<double>::quiet_NaN();
  double gain_sigma = std::numeric_limits<double>::quiet_NaN();
  double bandwidth_hz = std::numeric_limits<double>::quiet_NaN();
  std::string column;  // the pressure column fitted, e.g. "P1[Pa]"
};

}  // namespace probecal
