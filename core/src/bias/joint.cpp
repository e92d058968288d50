// The joint method (bias_correction.hpp): one weighted least-squares problem in Ceres over the
// free biases. Residuals, each divided by its noise so the covariance (J^T J)^-1 means something:
//   the high-passed horizontal wind at every other sample, a function of dt alone (the other
//     biases frozen at the start of each weighting pass), the mean vertical wind (dtheta),
//   the conditioned differences of Eqs. 12-13 (zeta, dphi, dgamma),
//     or for Eq. 15 the horizontal wind about its mean at every 20th sample;
// each group's noise: residual_noise.cpp.
// No prior: a parameter the segment does not determine (dphi on an orbit acts on the horizontal
// means almost exactly like dgamma * alpha) is held at its null value by the caller, not tied to
// a prior whose sigma would then be reported as if it were an estimate (issue 24). Every residual
// is a linear filter of the wind, so the Jacobian is the same filter applied to BiasProblem's
// exact derivatives. The solve starts from the staged answer and from the dt of every filter
// whose scan had a minimum, with one weighting, and is reweighted once at the best.
#include <ceres/ceres.h>
#include <ceres/manifold.h>

#include <array>
#include <cmath>
#include <limits>

#include "bias_internal.hpp"

namespace probecal::bias::detail {
namespace {

constexpr std::size_t kVarianceStride = 20;

class JointCost final : public ceres::CostFunction {
 public:
  // all_derivatives: the high-passed rows carry their derivatives with respect to every bias
  // (for the information: a slow filter's rows see dgamma as much as dt); else dt's alone.
  JointCost(Evaluator& eval, bool conditioned, const ResidualWeights& weights,
            const Vector5& frozen, bool all_derivatives = false)
      : eval_(eval),
        conditioned_(conditioned),
        all_derivatives_(all_derivatives),
        w_(weights),
        frozen_(frozen) {
    cutoff_ = eval.dt_cutoff();
    const std::size_t m = hp_problem_.size();
    rate_ = hp_problem_.rate_hz();
    window_ = FilterEdge(rate_, cutoff_);
    const std::size_t hp_stride = hp_problem_.stride() > 1 ? 1 : kHighPassStride;
    for (std::size_t j = window_; j + window_ < m; j += hp_stride) hp_rows_.push_back(j);
    if (!conditioned_) {
      const std::size_t stride = std::max<std::size_t>(1, kVarianceStride / eval.coarse().stride());
      for (std::size_t j = 0; j < eval.coarse().size(); j += stride) var_rows_.push_back(j);
    }
    set_num_residuals(
        static_cast<int>(2 * hp_rows_.size() + 1 + (conditioned_ ? 2 : 2 * var_rows_.size())));
    mutable_parameter_block_sizes()->push_back(kParameters);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    Vector5 x;
    for (int k = 0; k < kParameters; ++k) x[static_cast<std::size_t>(k)] = parameters[0][k];
    const bool jac = jacobians != nullptr && jacobians[0] != nullptr;
    // The high-passed rows see dt alone (the other biases frozen): through them the flow's own
    // fast variance would pull zeta and the angles towards a smaller measured turbulence.
    Vector5 y = all_derivatives_ ? x : frozen_;
    y[kDeltaT] = x[kDeltaT];
    eval_.Count();
    if (!hp_problem_.Evaluate(FromArray(y), wind_, jac)) return false;
    double* J = jac ? jacobians[0] : nullptr;
    std::size_t row = 0;
    const auto put = [&](double r, const double* d) {
      residuals[row] = r;
      if (J != nullptr) {
        for (int k = 0; k < kParameters; ++k) J[row * kParameters + k] = d[k];
      }
      ++row;
    };
    // High-passed horizontal wind.
    FilterForDeltaT(wind_.east, rate_, cutoff_, hp_e_);
    FilterForDeltaT(wind_.north, rate_, cutoff_, hp_n_);
    if (jac) {
      for (int k = 0; k < kParameters; ++k) {
        if (k != kDeltaT && !all_derivatives_) continue;
        FilterForDeltaT(wind_.d_east[k], rate_, cutoff_, hp_de_[k]);
        FilterForDeltaT(wind_.d_north[k], rate_, cutoff_, hp_dn_[k]);
      }
    }
    double d[kParameters];
    for (std::size_t j : hp_rows_) {
      for (int c = 0; c < 2; ++c) {
        const double r = (c == 0 ? hp_e_[j] : hp_n_[j]) * w_.highpass;
        const bool ok = std::isfinite(r);
        for (int k = 0; k < kParameters; ++k) {
          d[k] = ok && jac && (k == kDeltaT || all_derivatives_)
                     ? (c == 0 ? hp_de_[k][j] : hp_dn_[k][j]) * w_.highpass
                     : 0.0;
        }
        put(ok ? r : 0.0, d);
      }
    }
    eval_.Count();
    if (!eval_.coarse().Evaluate(FromArray(x), wind_, jac)) return false;
    // Mean vertical wind.
    {
      double s = 0.0, ds[kParameters] = {};
      std::size_t n = 0;
      for (std::size_t j = 0; j < wind_.size(); ++j) {
        if (!std::isfinite(wind_.up[j])) continue;
        s += wind_.up[j];
        if (jac) {
          for (int k = 0; k < kParameters; ++k) ds[k] += wind_.d_up[k][j];
        }
        ++n;
      }
      const double inv = n > 0 ? w_.vertical / static_cast<double>(n) : 0.0;
      for (double& v : ds) v *= inv;
      put(s * inv, ds);
    }
    if (conditioned_) {
      const Conditioning& c = eval_.conditioning();
      double se[2] = {}, sn[2] = {}, dse[2][kParameters] = {}, dsn[2][kParameters] = {};
      std::size_t n[2] = {};
      for (std::size_t j = 0; j < wind_.size(); ++j) {
        const std::uint8_t side = c.side[j];
        if (side > 1 || !std::isfinite(wind_.east[j]) || !std::isfinite(wind_.north[j])) continue;
        se[side] += wind_.east[j];
        sn[side] += wind_.north[j];
        if (jac) {
          for (int k = 0; k < kParameters; ++k) {
            dse[side][k] += wind_.d_east[k][j];
            dsn[side][k] += wind_.d_north[k][j];
          }
        }
        ++n[side];
      }
      const double a = n[1] > 0 ? 1.0 / static_cast<double>(n[1]) : 0.0;
      const double b = n[0] > 0 ? 1.0 / static_cast<double>(n[0]) : 0.0;
      double du[kParameters], dv[kParameters];
      for (int k = 0; k < kParameters; ++k) {
        du[k] = (dse[1][k] * a - dse[0][k] * b) * w_.delta_u;
        dv[k] = (dsn[1][k] * a - dsn[0][k] * b) * w_.delta_v;
      }
      put((se[1] * a - se[0] * b) * w_.delta_u, du);
      put((sn[1] * a - sn[0] * b) * w_.delta_v, dv);
    } else {
      for (int comp = 0; comp < 2; ++comp) {
        const auto& v = comp == 0 ? wind_.east : wind_.north;
        const auto& dv = comp == 0 ? wind_.d_east : wind_.d_north;
        double mean = 0.0, dmean[kParameters] = {};
        std::size_t n = 0;
        for (std::size_t j : var_rows_) {
          if (!std::isfinite(v[j])) continue;
          mean += v[j];
          if (jac) {
            for (int k = 0; k < kParameters; ++k) dmean[k] += dv[k][j];
          }
          ++n;
        }
        const double inv = n > 0 ? 1.0 / static_cast<double>(n) : 0.0;
        mean *= inv;
        for (double& dm : dmean) dm *= inv;
        for (std::size_t j : var_rows_) {
          const bool ok = std::isfinite(v[j]);
          for (int k = 0; k < kParameters; ++k) {
            d[k] = ok && jac ? (dv[k][j] - dmean[k]) * w_.variance : 0.0;
          }
          put(ok ? (v[j] - mean) * w_.variance : 0.0, d);
        }
      }
    }
    return true;
  }

 private:
  Evaluator& eval_;
  const BiasProblem& hp_problem_ = eval_.ProblemFor(eval_.dt_cutoff());
  bool conditioned_, all_derivatives_;
  ResidualWeights w_;
  Vector5 frozen_;
  double rate_ = 200.0, cutoff_ = 1.0;
  std::size_t window_ = 3;
  std::vector<std::size_t> hp_rows_, var_rows_;
  mutable SegmentWind wind_;
  mutable std::vector<double> hp_e_, hp_n_;
  mutable std::array<std::vector<double>, kParameters> hp_de_, hp_dn_;
};

}  // namespace

Matrix5 InformationAt(Evaluator& eval, const Vector5& x) {
  const bool conditioned = eval.options().objective == BiasObjective::kConditioned;
  // The filtered rows count for dt alone, as in the solve: with every derivative, a slow filter's
  // rows claimed dphi determined on an orbit (its -0.36 deg against a true 0.9, "sigma 0.12").
  const JointCost cost(eval, conditioned, NoiseWeights(eval, x, conditioned), x, false);
  const int m = cost.num_residuals();
  std::vector<double> residuals(static_cast<std::size_t>(m));
  std::vector<double> jacobian(static_cast<std::size_t>(m) * kParameters);
  const double* parameters[] = {x.data()};
  double* jacobians[] = {jacobian.data()};
  Matrix5 info = Matrix5::Zero();
  if (!cost.Evaluate(parameters, residuals.data(), jacobians)) return info;
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, kParameters, Eigen::RowMajor>> j(
      jacobian.data(), m, kParameters);
  return j.transpose() * j;
}

CovarianceOfFree CovarianceFrom(const Matrix5& info, const Mask5& free) {
  CovarianceOfFree out;
  out.covariance.setZero();
  out.sigma.fill(0.0);
  std::vector<int> index;
  for (int k = 0; k < kParameters; ++k) {
    if (free[static_cast<std::size_t>(k)]) index.push_back(k);
  }
  const auto n = static_cast<Eigen::Index>(index.size());
  if (n == 0) return out;
  Eigen::MatrixXd block(n, n);
  for (Eigen::Index a = 0; a < n; ++a) {
    for (Eigen::Index b = 0; b < n; ++b) block(a, b) = info(index[a], index[b]);
  }
  // Eigen-decomposition of the scaled block: directions whose information is below 1e-10 of the
  // largest are not seen by the data; a parameter that leans on them has no finite variance.
  Eigen::VectorXd scale = block.diagonal().cwiseAbs().cwiseSqrt();
  for (Eigen::Index a = 0; a < n; ++a) {
    if (!(scale(a) > 0.0)) scale(a) = 1.0;
  }
  const Eigen::MatrixXd scaled =
      scale.asDiagonal().inverse() * block * scale.asDiagonal().inverse();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(scaled);
  const Eigen::VectorXd lambda = eig.eigenvalues();
  const double top = lambda.maxCoeff();
  Eigen::MatrixXd inverse = Eigen::MatrixXd::Zero(n, n);
  std::vector<double> blind(static_cast<std::size_t>(n), 0.0);
  for (Eigen::Index e = 0; e < n; ++e) {
    const Eigen::VectorXd v = eig.eigenvectors().col(e);
    if (lambda(e) > 1e-10 * top && top > 0.0) {
      inverse += v * v.transpose() / lambda(e);
    } else {
      for (Eigen::Index a = 0; a < n; ++a) blind[static_cast<std::size_t>(a)] += v(a) * v(a);
    }
  }
  const Eigen::MatrixXd cov = scale.asDiagonal().inverse() * inverse * scale.asDiagonal().inverse();
  for (Eigen::Index a = 0; a < n; ++a) {
    const auto k = static_cast<std::size_t>(index[a]);
    for (Eigen::Index b = 0; b < n; ++b) out.covariance(index[a], index[b]) = cov(a, b);
    const double b2 = blind[static_cast<std::size_t>(a)];
    out.blind[k] = b2;
    out.sigma[k] =
        b2 > 1e-6 ? std::numeric_limits<double>::infinity() : std::sqrt(std::max(0.0, cov(a, a)));
  }
  return out;
}

void CovarianceAt(Evaluator& eval, const Vector5& x, const Mask5& free,
                  BiasCorrectionSummary& out) {
  const CovarianceOfFree c = CovarianceFrom(InformationAt(eval, x), free);
  for (int a = 0; a < kParameters; ++a) {
    for (int b = 0; b < kParameters; ++b) {
      out.covariance[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)] = c.covariance(a, b);
    }
  }
  out.sigma = c.sigma;
}

Status SolveJoint(Evaluator& eval, Vector5& x, const Bounds& bounds, const Mask5& free,
                  BiasCorrectionSummary& out) {
  const bool conditioned = eval.options().objective == BiasObjective::kConditioned;
  StageReport stage;
  stage.name = "joint";
  stage.objective = conditioned
                        ? "high-passed variance + <W> + Eqs. 12-13 (least squares, reweighted)"
                        : "high-passed variance + <W> + Eq. 15 (least squares, reweighted)";
  const int start = eval.evaluations();
  std::vector<int> constant;
  for (int k = 0; k < kParameters; ++k) {
    if (!free[static_cast<std::size_t>(k)]) constant.push_back(k);
  }
  if (constant.size() == kParameters) return {};
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 200;
  options.function_tolerance = 1e-12;
  options.parameter_tolerance = 1e-10;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;  // no glog lines on stderr (issue 17)
  options.minimizer_progress_to_stdout = false;
  const auto solve = [&](Vector5& y, const ResidualWeights& weights,
                         ceres::Solver::Summary& summary) {
    ceres::Problem problem;
    problem.AddResidualBlock(new JointCost(eval, conditioned, weights, y), nullptr, y.data());
    if (!constant.empty()) {
      problem.SetManifold(y.data(), new ceres::SubsetManifold(kParameters, constant));
    }
    for (int k = 0; k < kParameters; ++k) {
      problem.SetParameterLowerBound(y.data(), k, bounds.lower[static_cast<std::size_t>(k)]);
      problem.SetParameterUpperBound(y.data(), k, bounds.upper[static_cast<std::size_t>(k)]);
    }
    ceres::Solve(options, &problem, &summary);
  };
  // Several starts: the staged answer and the dt of every filter whose scan had a minimum (a
  // wrong dt basin is the joint solve's failure); the same weights for all, the lowest cost wins.
  const ResidualWeights first = NoiseWeights(eval, x, conditioned);
  std::vector<double> starts = {x[kDeltaT]};
  if (free[kDeltaT]) {
    for (double dt : eval.dt_candidates()) {
      bool near = false;
      for (double s : starts) near = near || std::abs(s - dt) < 0.02;
      if (!near) starts.push_back(dt);
    }
  }
  Vector5 best = x;
  double best_cost = std::numeric_limits<double>::infinity();
  ceres::Solver::Summary summary;
  for (double dt : starts) {
    Vector5 y = x;
    y[kDeltaT] = std::clamp(dt, bounds.lower[kDeltaT], bounds.upper[kDeltaT]);
    ceres::Solver::Summary s;
    solve(y, first, s);
    if (s.IsSolutionUsable() && s.final_cost < best_cost) {
      best_cost = s.final_cost;
      best = y;
      summary = s;
    }
  }
  if (!std::isfinite(best_cost)) {
    return MakeError(ErrorCode::kNumerical,
                     "bias (joint): Ceres found no usable solution: " + summary.message);
  }
  // Once more with the noise weighed at the solution.
  stage.before = summary.initial_cost;
  {
    Vector5 y = best;
    ceres::Solver::Summary s;
    solve(y, NoiseWeights(eval, best, conditioned), s);
    if (s.IsSolutionUsable()) {
      best = y;
      summary = s;
    }
  }
  stage.after = summary.final_cost;
  if (summary.termination_type == ceres::NO_CONVERGENCE) {
    out.warnings.push_back("joint: Ceres stopped at its iteration limit (" + summary.message + ")");
  }
  for (int k = 0; k < kParameters; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (!free[i]) continue;
    const double margin = 1e-3 * (bounds.upper[i] - bounds.lower[i]);
    if (best[i] <= bounds.lower[i] + margin || best[i] >= bounds.upper[i] - margin) {
      out.warnings.push_back(std::string("joint: ") + ParameterName(k) + " ended at its bound (" +
                             std::to_string(best[i]) + ")");
    }
  }
  x = best;
  stage.evaluations = eval.evaluations() - start;
  out.stages.push_back(stage);
  return {};
}

}  // namespace probecal::bias::detail
