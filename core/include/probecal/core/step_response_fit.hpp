// The frequency response of a probe's pressure chain (pneumatic tube + transducer) from a step
// test. Model: y(t) = y0 + A s(t - t_step - tau), where s is the unit step response of a
// second-order system with natural frequency wn = 2 pi fn and damping ratio zeta (s = 0 before the
// onset), t_step the instant the input step was applied (0 by the file convention) and tau the
// pure delay. y0, A, fn, zeta and tau are fitted by nonlinear least squares (Ceres,
// Levenberg-Marquardt, analytic derivatives) from initial guesses read off the record; the
// uncertainties come from the covariance of the fit. Ceres stays out of this header.
// Method and file format: docs/frequency-response.md.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "probecal/core/error.hpp"
#include "probecal/core/frequency_response.hpp"

namespace probecal {

// The five model parameters, in the data's unit (Pa) and SI.
struct StepResponseParams {
  double initial_level = 0.0;  // y0: the level before the step
  double step = 1.0;           // A: final level - initial level (negative for a falling step)
  double natural_frequency_hz = std::numeric_limits<double>::quiet_NaN();
  double damping_ratio = std::numeric_limits<double>::quiet_NaN();
  double delay_s = 0.0;  // tau: response onset - t_step
};

// One recorded (or simulated) step test: samples of one pressure channel.
struct StepRecord {
  std::vector<double> time_s;    // strictly increasing
  std::vector<double> value;     // in `unit` (the readers convert to Pa)
  double step_time_s = 0.0;      // when the input step was applied, in the time base of time_s
  std::string column = "p[Pa]";  // the column the values came from
  std::string unit = "Pa";
  std::string source;  // file name or "simulator"
};

// The unit step response s in dimensionless time y = wn (t - onset), with its partial derivatives
// (ds/dy is the impulse response divided by wn). s = ds/dy = ds/dzeta = 0 for y <= 0, and
// s(0) = s'(0) = 0, so the model is C1 in the onset. One formula for every zeta, analytic in
// 1 - zeta^2 (no special case or loss of accuracy at zeta = 1), free of overflow for large zeta.
struct UnitStepTerms {
  double s = 0.0;
  double ds_dy = 0.0;
  double ds_dzeta = 0.0;
};
UnitStepTerms UnitStepTermsAt(double y, double damping_ratio);

// s at x = t - onset in seconds.
double UnitStepResponse(double x_s, double natural_frequency_hz, double damping_ratio);

// y(t) of the model for parameters p and input-step instant `step_time_s`.
double StepResponseModel(double t_s, const StepResponseParams& p, double step_time_s = 0.0);

// The -3 dB frequency of |H(j w)| for the second-order system (no delay).
double Bandwidth3dBHz(double natural_frequency_hz, double damping_ratio);

// A synthetic step test: samples t_k = k / rate_hz for k = 0 .. round(duration_s * rate_hz) - 1,
// the input step at `step_time_s`, white Gaussian noise of `noise_rms` (data unit). The same seed
// gives the same record on every platform (splitmix64 + Box-Muller).
Result<StepRecord> SimulateStepResponse(const StepResponseParams& params, double rate_hz,
                                        double duration_s, double step_time_s, double noise_rms,
                                        std::uint64_t seed);

struct StepFitOptions {
  double step_time_s = 0.0;         // when the input step was applied (file convention: 0)
  std::size_t min_samples = 32;     // fewer samples: an error
  double min_step_to_noise = 10.0;  // |step| must exceed this many noise sigmas
  int max_iterations = 200;         // Levenberg-Marquardt iterations
  // Input step in the data's unit; when finite and non-zero the gain is step / nominal_step.
  double nominal_step = std::numeric_limits<double>::quiet_NaN();

  [[nodiscard]] Status Validate() const;
};

// What the minimiser reported, in the spirit of ceres::Solver::Summary.
struct StepFitSolverReport {
  bool converged = false;  // terminated by a convergence criterion, solution usable
  int iterations = 0;      // of the chosen start
  int starts = 0;          // initial guesses tried (the best final cost wins)
  double initial_cost = 0.0;
  double final_cost = 0.0;  // 0.5 sum r^2, r in the data's unit
  std::string message;      // the solver's own words
};

struct StepResponseFit {
  StepResponseParams params;
  StepResponseParams sigma;          // one standard deviation of each parameter
  StepResponseParams initial_guess;  // of the chosen start
  // Covariance of (y0, A, fn, zeta, tau), scaled by the residual variance; NaN when singular.
  std::array<std::array<double, 5>, 5> covariance{};
  double rms_residual = std::numeric_limits<double>::quiet_NaN();    // data unit
  double noise_estimate = std::numeric_limits<double>::quiet_NaN();  // from second differences
  double sample_rate_hz = std::numeric_limits<double>::quiet_NaN();  // median of 1 / dt
  std::size_t samples = 0;
  StepFitSolverReport solver;
  FrequencyResponse response;  // the summary stored with a probe
  std::vector<std::string> warnings;
};

// Fits the model to samples (t, y). Errors: kInvalidArgument for too few samples, NaN/inf values,
// time not strictly increasing, no detectable step or no samples before it; kNumerical when the
// solver gives no usable solution.
Result<StepResponseFit> FitStepResponse(std::span<const double> time_s, std::span<const double> y,
                                        const StepFitOptions& options = {});

// The same on a record: its step_time_s replaces options.step_time_s, its source and column go
// into the result's FrequencyResponse.
Result<StepResponseFit> FitStepRecord(const StepRecord& record, StepFitOptions options = {});

}  // namespace probecal
