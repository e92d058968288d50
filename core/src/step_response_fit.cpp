// The step-response fit: Levenberg-Marquardt (Ceres, dense QR) on y0, A, fn, zeta, tau with the
// analytic Jacobian of UnitStepTermsAt (step_response_model.cpp). The problem is
// solved in scaled parameters (levels in units of the guessed step, time in units of the guessed
// natural period) so every column of the Jacobian is O(1); results and covariance are mapped
// back. The covariance is Ceres' (J^T J)^-1 (dense SVD) times the residual variance
// 2 cost / (N - 5), i.e. it assumes white residuals.
#include <ceres/ceres.h>

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <string>

#include "probecal/core/step_response_fit.hpp"
#include "step_response_guess.hpp"

namespace probecal {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr int kParams = 5;  // y0, A, fn, zeta, tau (scaled)

// The affine map between physical and scaled parameters, fixed by the first guess.
struct Scaling {
  double level = 0.0;      // y0 of the guess
  double magnitude = 1.0;  // |A| of the guess
  double frequency = 1.0;  // fn of the guess [Hz]
  double onset = 0.0;      // onset of the guess (record time base) [s]
  double step_time = 0.0;  // options.step_time_s

  std::array<double, kParams> ToScaled(const StepResponseParams& p) const {
    return {(p.initial_level - level) / magnitude, p.step / magnitude,
            p.natural_frequency_hz / frequency, p.damping_ratio,
            (p.delay_s + step_time - onset) * frequency};
  }
  StepResponseParams FromScaled(const std::array<double, kParams>& s) const {
    StepResponseParams p;
    p.initial_level = level + magnitude * s[0];
    p.step = magnitude * s[1];
    p.natural_frequency_hz = frequency * s[2];
    p.damping_ratio = s[3];
    p.delay_s = onset - step_time + s[4] / frequency;
    return p;
  }
  // d(physical)/d(scaled), diagonal.
  std::array<double, kParams> Derivatives() const {
    return {magnitude, magnitude, frequency, 1.0, 1.0 / frequency};
  }
};

// Residuals (data - model) of all samples in scaled units, with the analytic Jacobian.
class StepResiduals final : public ceres::CostFunction {
 public:
  StepResiduals(const std::vector<double>& t, const std::vector<double>& y) : t_(t), y_(y) {
    set_num_residuals(static_cast<int>(t_.size()));
    mutable_parameter_block_sizes()->push_back(kParams);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double* p = parameters[0];
    const double wn = kTwoPi * p[2];
    double* jac = jacobians != nullptr ? jacobians[0] : nullptr;
    for (std::size_t k = 0; k < t_.size(); ++k) {
      const double x = t_[k] - p[4];
      const UnitStepTerms s = UnitStepTermsAt(wn * x, p[3]);
      residuals[k] = y_[k] - (p[0] + p[1] * s.s);
      if (jac != nullptr) {
        double* row = jac + k * kParams;
        row[0] = -1.0;
        row[1] = -s.s;
        row[2] = -p[1] * s.ds_dy * kTwoPi * x;
        row[3] = -p[1] * s.ds_dzeta;
        row[4] = p[1] * s.ds_dy * wn;
      }
    }
    return true;
  }

 private:
  const std::vector<double>& t_;  // (t - onset guess) * fn guess
  const std::vector<double>& y_;  // (y - y0 guess) / |A guess|
};

struct ScaledData {
  std::vector<double> t, y;
};

struct Bounds {
  std::array<double, kParams> lo, hi;
};

void BuildProblem(ceres::Problem& problem, const ScaledData& data, double* p, const Bounds& b) {
  problem.AddResidualBlock(new StepResiduals(data.t, data.y), nullptr, p);
  for (int i = 0; i < kParams; ++i) {
    if (std::isfinite(b.lo[i])) problem.SetParameterLowerBound(p, i, b.lo[i]);
    if (std::isfinite(b.hi[i])) problem.SetParameterUpperBound(p, i, b.hi[i]);
  }
}

// sigma_min / sigma_max of the Jacobian (scaled parameters) at the problem's current values.
constexpr double kMinReciprocalCondition = 1e-6;  // Ceres' own limit is 1e-7 (on J^T J, 1e-14)

double ReciprocalCondition(ceres::Problem& problem) {
  ceres::CRSMatrix crs;
  double cost = 0.0;
  if (!problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, &crs)) {
    return 0.0;
  }
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) j(r, crs.cols[k]) = crs.values[k];
  }
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(j).singularValues();
  if (!(sv(0) > 0.0) || !sv.allFinite()) return 0.0;
  return sv(sv.size() - 1) / sv(0);
}

struct Attempt {
  std::array<double, kParams> p{};
  ceres::Solver::Summary summary;
  StepResponseParams start;
};

std::string Number(double v, int digits = 4) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

Status ValidateSamples(std::span<const double> t, std::span<const double> y,
                       const StepFitOptions& o) {
  if (t.size() != y.size()) {
    return MakeError(ErrorCode::kInvalidArgument, "time and value counts differ (" +
                                                      std::to_string(t.size()) + " vs " +
                                                      std::to_string(y.size()) + ")");
  }
  if (t.size() < o.min_samples) {
    return MakeError(ErrorCode::kInvalidArgument, "too few samples: " + std::to_string(t.size()) +
                                                      " (at least " +
                                                      std::to_string(o.min_samples) + " needed)");
  }
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (!std::isfinite(t[k]) || !std::isfinite(y[k])) {
      return MakeError(ErrorCode::kInvalidArgument, "sample " + std::to_string(k + 1) + ": " +
                                                        (std::isfinite(t[k]) ? "value" : "time") +
                                                        " is not a finite number");
    }
    if (k > 0 && !(t[k] > t[k - 1])) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "time is not strictly increasing at sample " + std::to_string(k + 1) + " (" +
                           Number(t[k], 9) + " s after " + Number(t[k - 1], 9) + " s)");
    }
  }
  return {};
}

// Covariance at the chosen end point, into fit.covariance (physical units). Ceres refuses (and
// logs) a near-singular J^T J; the conditioning of J is checked first so that an unidentifiable
// fit is reported as such, quietly.
void AddCovariance(const ScaledData& data, const Bounds& bounds, const Scaling& sc, Attempt& best,
                   StepResponseFit& fit) {
  for (auto& row : fit.covariance) row.fill(std::numeric_limits<double>::quiet_NaN());
  ceres::Problem problem;
  BuildProblem(problem, data, best.p.data(), bounds);
  if (const double rc = ReciprocalCondition(problem); !(rc > kMinReciprocalCondition)) {
    fit.warnings.push_back(
        "the parameters are not separately identifiable from this record (reciprocal condition " +
        Number(rc, 2) + "): no uncertainties; sample faster or with less noise");
    fit.solver.converged = false;
    return;
  }
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.num_threads = 1;
  ceres::Covariance covariance(co);
  const double* block = best.p.data();
  const std::vector<std::pair<const double*, const double*>> blocks{{block, block}};
  double c[kParams * kParams];
  if (!covariance.Compute(blocks, &problem) || !covariance.GetCovarianceBlock(block, block, c)) {
    fit.warnings.push_back("the covariance is singular: no uncertainties");
    return;
  }
  const double dof = static_cast<double>(data.y.size()) - kParams;
  const double variance = 2.0 * best.summary.final_cost / dof;  // scaled residual variance
  const auto d = sc.Derivatives();
  for (int i = 0; i < kParams; ++i) {
    for (int j = 0; j < kParams; ++j) {
      fit.covariance[i][j] = c[i * kParams + j] * variance * d[i] * d[j];
    }
  }
}

// Warnings about the record and the result; a parameter stopped at a bound is not converged.
void AddWarnings(std::span<const double> time_s, const StepFitOptions& options,
                 const Bounds& bounds, const Attempt& best, StepResponseFit& fit) {
  const StepResponseParams& p = fit.params;
  for (int i = 2; i <= 3; ++i) {
    const double v = best.p[i];
    const bool at_top = v >= bounds.hi[i] * (1 - 1e-9);
    if (v <= bounds.lo[i] * (1 + 1e-9) || at_top) {
      fit.warnings.push_back(
          i == 2 && at_top
              ? "natural frequency stopped at the Nyquist frequency: the fast part of the "
                "response is not resolved (sample faster or with less noise)"
              : std::string(i == 2 ? "natural frequency" : "damping ratio") +
                    " stopped at a bound of the search: the fit is not trustworthy");
      fit.solver.converged = false;
    }
  }
  if (p.natural_frequency_hz > 0.1 * fit.sample_rate_hz) {
    fit.warnings.push_back("fewer than 10 samples per natural period (" +
                           Number(fit.sample_rate_hz / p.natural_frequency_hz, 3) +
                           "): sample faster");
  }
  const double wn = kTwoPi * p.natural_frequency_hz;
  const double zeta = p.damping_ratio;
  const double slowest = zeta < 1.0 ? zeta * wn : wn / (zeta + std::sqrt(zeta * zeta - 1.0));
  const double settled = (time_s.back() - (options.step_time_s + p.delay_s)) * slowest;
  if (settled < 5.0) {
    fit.warnings.push_back("the record ends " + Number(settled, 2) +
                           " time constants after the onset (5 or more recommended)");
  }
  if (p.delay_s < 0.0) {
    fit.warnings.push_back(
        "negative delay: the response starts before the input step time (is t = 0 the trigger "
        "instant?)");
  }
  if (fit.noise_estimate > 0.0 && fit.rms_residual > 2.0 * fit.noise_estimate) {
    fit.warnings.push_back("rms residual " + Number(fit.rms_residual) +
                           " exceeds twice the noise estimate " + Number(fit.noise_estimate) +
                           ": the second-order model may not describe this chain");
  }
  if (best.summary.termination_type != ceres::CONVERGENCE) {
    fit.warnings.push_back("the solver did not converge: " + fit.solver.message);
  }
}

}  // namespace

Status StepFitOptions::Validate() const {
  if (!std::isfinite(step_time_s)) {
    return MakeError(ErrorCode::kInvalidArgument, "step time must be finite");
  }
  if (min_samples < 8) return MakeError(ErrorCode::kInvalidArgument, "min_samples must be >= 8");
  if (!(min_step_to_noise > 0.0) || !std::isfinite(min_step_to_noise)) {
    return MakeError(ErrorCode::kInvalidArgument, "min_step_to_noise must be a finite value > 0");
  }
  if (max_iterations < 1) return MakeError(ErrorCode::kInvalidArgument, "max_iterations >= 1");
  if (std::isinf(nominal_step) || nominal_step == 0.0) {
    return MakeError(ErrorCode::kInvalidArgument, "nominal step must be finite and non-zero");
  }
  return {};
}

Result<StepResponseFit> FitStepResponse(std::span<const double> time_s, std::span<const double> y,
                                        const StepFitOptions& options) {
  if (auto ok = options.Validate(); !ok) return std::unexpected(ok.error());
  if (auto ok = ValidateSamples(time_s, y, options); !ok) return std::unexpected(ok.error());
  auto guess = step_guess::GuessStepParameters(time_s, y, options);
  if (!guess) return std::unexpected(guess.error());

  const StepResponseParams& first = guess->starts.front();
  Scaling sc;
  sc.level = first.initial_level;
  sc.magnitude = std::abs(first.step);
  sc.frequency = first.natural_frequency_hz;
  sc.onset = guess->onset_s;
  sc.step_time = options.step_time_s;
  ScaledData data;
  data.t.resize(time_s.size());
  data.y.resize(y.size());
  for (std::size_t k = 0; k < y.size(); ++k) {
    data.t[k] = (time_s[k] - sc.onset) * sc.frequency;
    data.y[k] = (y[k] - sc.level) / sc.magnitude;
  }
  // fn within [1e-3, 1e3] of its guess and below the Nyquist frequency; zeta in [1e-3, 100].
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Bounds bounds{{nan, nan, 1e-3, 1e-3, nan},
                {nan, nan, std::min(1e3, 0.5 * guess->sample_rate_hz / sc.frequency), 100.0, nan}};

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = 1e-12;
  so.parameter_tolerance = 1e-12;
  so.gradient_tolerance = 1e-14;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;

  std::optional<Attempt> best;
  for (const StepResponseParams& start : guess->starts) {
    Attempt a;
    a.start = start;
    a.p = sc.ToScaled(start);
    for (int i = 0; i < kParams; ++i) {
      a.p[i] = std::clamp(a.p[i], std::isfinite(bounds.lo[i]) ? bounds.lo[i] : a.p[i],
                          std::isfinite(bounds.hi[i]) ? bounds.hi[i] : a.p[i]);
    }
    ceres::Problem problem;
    BuildProblem(problem, data, a.p.data(), bounds);
    ceres::Solve(so, &problem, &a.summary);
    if (!a.summary.IsSolutionUsable()) continue;
    if (!best || a.summary.final_cost < best->summary.final_cost) best = a;
  }
  if (!best) {
    return MakeError(ErrorCode::kNumerical, "the step-response fit found no usable solution");
  }

  StepResponseFit fit;
  const double s2 = sc.magnitude * sc.magnitude;  // scaled cost -> data unit^2
  fit.params = sc.FromScaled(best->p);
  fit.initial_guess = best->start;
  fit.samples = y.size();
  fit.noise_estimate = guess->noise;
  fit.sample_rate_hz = guess->sample_rate_hz;
  fit.solver.converged = best->summary.termination_type == ceres::CONVERGENCE;
  fit.solver.iterations = static_cast<int>(best->summary.iterations.size()) - 1;
  fit.solver.starts = static_cast<int>(guess->starts.size());
  fit.solver.initial_cost = best->summary.initial_cost * s2;
  fit.solver.final_cost = best->summary.final_cost * s2;
  fit.solver.message = best->summary.message;
  fit.rms_residual = std::sqrt(2.0 * fit.solver.final_cost / static_cast<double>(y.size()));

  AddCovariance(data, bounds, sc, *best, fit);
  auto sd = [&](int i) { return std::sqrt(fit.covariance[i][i]); };
  fit.sigma = {sd(0), sd(1), sd(2), sd(3), sd(4)};

  AddWarnings(time_s, options, bounds, *best, fit);

  const StepResponseParams& p = fit.params;
  FrequencyResponse& r = fit.response;
  r.natural_frequency_hz = p.natural_frequency_hz;
  r.damping_ratio = p.damping_ratio;
  r.delay_s = p.delay_s;
  r.natural_frequency_sigma_hz = fit.sigma.natural_frequency_hz;
  r.damping_ratio_sigma = fit.sigma.damping_ratio;
  r.delay_sigma_s = fit.sigma.delay_s;
  r.rms_residual = fit.rms_residual;
  r.samples = static_cast<int>(y.size());
  r.step_size = p.step;
  r.step_size_sigma = fit.sigma.step;
  if (std::isfinite(options.nominal_step)) {
    r.gain = p.step / options.nominal_step;
    r.gain_sigma = fit.sigma.step / std::abs(options.nominal_step);
  }
  r.bandwidth_hz = Bandwidth3dBHz(p.natural_frequency_hz, p.damping_ratio);
  return fit;
}

Result<StepResponseFit> FitStepRecord(const StepRecord& record, StepFitOptions options) {
  options.step_time_s = record.step_time_s;
  auto fit = FitStepResponse(record.time_s, record.value, options);
  if (!fit) {
    if (record.source.empty() || record.source == "simulator") return fit;
    return std::unexpected(fit.error().At(record.source));
  }
  fit->response.source = record.source;
  fit->response.column = record.column;
  return fit;
}

}  // namespace probecal
