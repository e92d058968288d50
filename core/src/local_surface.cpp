#include "probecal/core/local_surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include <Eigen/QR>

namespace probecal {
namespace {

constexpr int LocalTerms(int degree) { return (degree + 1) * (degree + 2) / 2; }

// Weighted local design: rows sqrt(w_i) * [1, u, v, u^2, uv, v^2, ...] with u, v in units of h.
struct LocalSystem {
  Eigen::MatrixXd a;
  Eigen::VectorXd sqrt_w;
};

LocalSystem BuildSystem(double xs, double ys, const std::vector<double>& px,
                        const std::vector<double>& py, std::span<const int> idx, int degree) {
  const int k = static_cast<int>(idx.size());
  double h = 0.0;
  for (int i : idx) h = std::max(h, std::hypot(px[i] - xs, py[i] - ys));
  h = h * 1.1 + 1e-12;
  LocalSystem sys{Eigen::MatrixXd(k, LocalTerms(degree)), Eigen::VectorXd(k)};
  for (int r = 0; r < k; ++r) {
    const int i = idx[r];
    const double u = (px[i] - xs) / h;
    const double v = (py[i] - ys) / h;
    const double q = std::min(std::hypot(u, v), 1.0);
    const double t = 1.0 - q * q * q;
    const double sw = std::sqrt(t * t * t);
    sys.sqrt_w(r) = sw;
    // Monomials u^(d-j) v^j by products (std::pow per term was most of the cost of a build).
    double pu[4] = {1.0, u, u * u, u * u * u};
    double pv[4] = {1.0, v, v * v, v * v * v};
    int c = 0;
    for (int d = 0; d <= degree; ++d) {
      for (int j = 0; j <= d; ++j) sys.a(r, c++) = sw * pu[d - j] * pv[j];
    }
  }
  return sys;
}

// Value at the centre (the constant term) for each column of z; lowers the degree when the
// neighbourhood cannot support it (collinear points).
Eigen::RowVectorXd SolveCentre(double xs, double ys, const std::vector<double>& px,
                               const std::vector<double>& py, std::span<const int> idx, int degree,
                               const Eigen::MatrixXd& z) {
  for (int deg = degree; deg >= 0; --deg) {
    if (static_cast<int>(idx.size()) < LocalTerms(deg)) continue;
    const LocalSystem sys = BuildSystem(xs, ys, px, py, idx, deg);
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(sys.a);
    qr.setThreshold(1e-10);
    if (qr.rank() < LocalTerms(deg)) continue;
    const Eigen::MatrixXd rhs = sys.sqrt_w.asDiagonal() * z;
    return qr.solve(rhs).row(0);
  }
  return Eigen::RowVectorXd::Constant(z.cols(), std::numeric_limits<double>::quiet_NaN());
}

Eigen::MatrixXd Gather(const Eigen::MatrixXd& values, std::span<const int> idx, int col) {
  Eigen::MatrixXd z(static_cast<Eigen::Index>(idx.size()), col < 0 ? values.cols() : 1);
  for (std::size_t r = 0; r < idx.size(); ++r) {
    if (col < 0) {
      z.row(static_cast<Eigen::Index>(r)) = values.row(idx[r]);
    } else {
      z(static_cast<Eigen::Index>(r), 0) = values(idx[r], col);
    }
  }
  return z;
}

}  // namespace

Status LocalSurfaceOptions::Validate() const {
  if (fixed.empty() && (neighbour_candidates.empty() || degree_candidates.empty())) {
    return MakeError(ErrorCode::kInvalidArgument, "local method: no candidate settings");
  }
  for (int d : degree_candidates) {
    if (d < 1 || d > 3) return MakeError(ErrorCode::kInvalidArgument, "local degree must be 1..3");
  }
  for (const auto& s : fixed) {
    if (s.degree < 1 || s.degree > 3) {
      return MakeError(ErrorCode::kInvalidArgument, "local degree must be 1..3");
    }
    if (s.neighbours < LocalTerms(s.degree)) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "local method: " + std::to_string(s.neighbours) +
                           " neighbours cannot support degree " + std::to_string(s.degree));
    }
  }
  for (int k : neighbour_candidates) {
    if (k < 3)
      return MakeError(ErrorCode::kInvalidArgument, "local method: neighbours must be >= 3");
  }
  if (!(min_points_per_term >= 1.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "local method: min_points_per_term must be >= 1");
  }
  return {};
}

Result<LocalSurface> LocalSurface::FromPoints(std::vector<double> x, std::vector<double> y,
                                              Eigen::MatrixXd values, const InputScaling& scaling,
                                              std::vector<LocalFitSetting> settings,
                                              std::vector<double> loo_rmse) {
  if (x.size() != y.size() || static_cast<Eigen::Index>(x.size()) != values.rows()) {
    return MakeError(ErrorCode::kInvalidArgument, "local surface: point arrays differ in length");
  }
  if (static_cast<Eigen::Index>(settings.size()) != values.cols()) {
    return MakeError(ErrorCode::kInvalidArgument, "local surface: one setting per output needed");
  }
  for (const auto& s : settings) {
    if (s.degree < 1 || s.degree > 3 || s.neighbours < LocalTerms(s.degree) ||
        s.neighbours > static_cast<int>(x.size())) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "local surface: setting (k=" + std::to_string(s.neighbours) + ", degree " +
                           std::to_string(s.degree) + ") invalid for " + std::to_string(x.size()) +
                           " points");
    }
  }
  if (!loo_rmse.empty() && loo_rmse.size() != settings.size()) {
    return MakeError(ErrorCode::kInvalidArgument, "local surface: one LOO RMSE per output needed");
  }
  if (!values.allFinite()) {
    return MakeError(ErrorCode::kInvalidArgument, "local surface: values are not finite");
  }
  LocalSurface s;
  s.scaling_ = scaling;
  s.x_ = std::move(x);
  s.y_ = std::move(y);
  s.values_ = std::move(values);
  s.settings_ = std::move(settings);
  s.loo_rmse_ = std::move(loo_rmse);
  s.xs_.resize(s.x_.size());
  s.ys_.resize(s.y_.size());
  for (std::size_t i = 0; i < s.x_.size(); ++i) {
    s.xs_[i] = scaling.ScaleX(s.x_[i]);
    s.ys_[i] = scaling.ScaleY(s.y_[i]);
    if (!std::isfinite(s.xs_[i]) || !std::isfinite(s.ys_[i])) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "local surface: point " + std::to_string(i) + " is not finite");
    }
  }
  s.BuildTree();
  return s;
}

Result<LocalSurface> LocalSurface::Build(const SurfaceSamples& samples, const InputScaling& scaling,
                                         const LocalSurfaceOptions& options) {
  if (auto ok = options.Validate(); !ok) return std::unexpected(ok.error());
  if (samples.outputs == nullptr) {
    return MakeError(ErrorCode::kInvalidArgument, "local surface: no outputs");
  }
  const int m = static_cast<int>(samples.outputs->cols());
  const int n = static_cast<int>(samples.x.size());
  std::vector<LocalFitSetting> initial(m, LocalFitSetting{3, 1});
  if (n < 4) return MakeError(ErrorCode::kNumerical, "local surface: needs at least 4 points");
  auto built = FromPoints({samples.x.begin(), samples.x.end()},
                          {samples.y.begin(), samples.y.end()}, *samples.outputs, scaling, initial);
  if (!built) return built;
  LocalSurface s = std::move(*built);

  std::vector<LocalFitSetting> candidates;
  if (!options.fixed.empty()) {
    candidates = options.fixed;
  } else {
    for (int d : options.degree_candidates) {
      for (int k : options.neighbour_candidates) {
        if (k >= options.min_points_per_term * LocalTerms(d) && k < n) candidates.push_back({k, d});
      }
    }
  }
  if (candidates.empty()) {
    return MakeError(ErrorCode::kNumerical,
                     "local surface: " + std::to_string(n) + " points are too few for any setting");
  }
  int k_max = 0;
  for (const auto& c : candidates) k_max = std::max(k_max, c.neighbours);
  if (k_max >= n) {
    return MakeError(ErrorCode::kNumerical, "local surface: more neighbours requested than points");
  }

  // Leave-one-out: every candidate is judged at every point with that point removed.
  Eigen::MatrixXd sse = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(candidates.size()), m);
  std::vector<Eigen::MatrixXd> residuals(candidates.size(), Eigen::MatrixXd(n, m));
  std::vector<int> idx;
  for (int i = 0; i < n; ++i) {
    s.Nearest(s.xs_[i], s.ys_[i], k_max, i, idx);
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      const std::span<const int> nb(idx.data(), static_cast<std::size_t>(candidates[c].neighbours));
      const Eigen::RowVectorXd est = SolveCentre(s.xs_[i], s.ys_[i], s.xs_, s.ys_, nb,
                                                 candidates[c].degree, Gather(s.values_, nb, -1));
      const Eigen::RowVectorXd err = est - s.values_.row(i);
      residuals[c].row(i) = err.unaryExpr(
          [](double e) { return std::isfinite(e) ? e : std::numeric_limits<double>::infinity(); });
      for (int j = 0; j < m; ++j) {
        sse(static_cast<Eigen::Index>(c), j) +=
            std::isfinite(err(j)) ? err(j) * err(j) : std::numeric_limits<double>::infinity();
      }
    }
  }
  s.settings_.assign(m, candidates.front());
  s.loo_rmse_.assign(m, std::numeric_limits<double>::infinity());
  s.loo_residuals_.resize(n, m);
  for (int j = 0; j < m; ++j) {
    Eigen::Index best = j;
    if (options.fixed.size() != static_cast<std::size_t>(m)) sse.col(j).minCoeff(&best);
    s.settings_[j] = candidates[static_cast<std::size_t>(best)];
    s.loo_rmse_[j] = std::sqrt(sse(best, j) / n);
    s.loo_residuals_.col(j) = residuals[static_cast<std::size_t>(best)].col(j);
  }
  return s;
}

void LocalSurface::Evaluate(double x, double y, std::span<double> out) const {
  const double xs = scaling_.ScaleX(x);
  const double ys = scaling_.ScaleY(y);
  int k_max = 0;
  for (const auto& s : settings_) k_max = std::max(k_max, s.neighbours);
  thread_local std::vector<int> idx;
  Nearest(xs, ys, k_max, -1, idx);
  for (int j = 0; j < outputs(); ++j) {
    const std::span<const int> nb(idx.data(), static_cast<std::size_t>(settings_[j].neighbours));
    out[j] = SolveCentre(xs, ys, xs_, ys_, nb, settings_[j].degree, Gather(values_, nb, j))(0);
  }
}

Eigen::MatrixXd LocalSurface::LeaveOneOutResiduals() const {
  if (loo_residuals_.size() > 0) return loo_residuals_;
  const auto n = static_cast<int>(xs_.size());
  Eigen::MatrixXd out(n, outputs());
  int k_max = 0;
  for (const auto& s : settings_) k_max = std::max(k_max, s.neighbours);
  std::vector<int> idx;
  for (int i = 0; i < n; ++i) {
    Nearest(xs_[i], ys_[i], k_max, i, idx);
    for (int j = 0; j < outputs(); ++j) {
      const std::span<const int> nb(idx.data(), static_cast<std::size_t>(settings_[j].neighbours));
      const double est =
          SolveCentre(xs_[i], ys_[i], xs_, ys_, nb, settings_[j].degree, Gather(values_, nb, j))(0);
      out(i, j) =
          std::isfinite(est) ? est - values_(i, j) : std::numeric_limits<double>::infinity();
    }
  }
  return out;
}

void LocalSurface::BuildTree() {
  std::vector<int> order(xs_.size());
  std::iota(order.begin(), order.end(), 0);
  nodes_.clear();
  nodes_.reserve(order.size());
  // Iterative median split: (begin, end, depth, parent slot).
  struct Task {
    int begin, end, depth;
    int* slot;
  };
  std::vector<Task> stack;
  stack.push_back({0, static_cast<int>(order.size()), 0, &root_});
  while (!stack.empty()) {
    const Task t = stack.back();
    stack.pop_back();
    if (t.begin >= t.end) {
      *t.slot = -1;
      continue;
    }
    const int axis = t.depth % 2;
    const int mid = (t.begin + t.end) / 2;
    const auto& coord = axis == 0 ? xs_ : ys_;
    std::nth_element(order.begin() + t.begin, order.begin() + mid, order.begin() + t.end,
                     [&](int a, int b) { return coord[a] < coord[b]; });
    const int id = static_cast<int>(nodes_.size());
    nodes_.push_back(Node{order[mid], -1, -1, axis});
    *t.slot = id;
    // nodes_ is reserved, so these addresses stay valid.
    stack.push_back({t.begin, mid, t.depth + 1, &nodes_[id].left});
    stack.push_back({mid + 1, t.end, t.depth + 1, &nodes_[id].right});
  }
}

void LocalSurface::Nearest(double xs, double ys, int k, int skip, std::vector<int>& out) const {
  // Best k so far as (squared distance, index), sorted ascending.
  thread_local std::vector<std::pair<double, int>> best;
  best.clear();
  auto worst = [&] {
    return static_cast<int>(best.size()) < k ? std::numeric_limits<double>::infinity()
                                             : best.back().first;
  };
  // Depth-first, near side first; a far side is visited only if its splitting plane is closer
  // than the current k-th neighbour.
  struct Pending {
    int node;
    double plane_d2;
  };
  thread_local std::vector<Pending> pending;
  pending.clear();
  if (root_ >= 0) pending.push_back({root_, 0.0});
  while (!pending.empty()) {
    const Pending p = pending.back();
    pending.pop_back();
    if (p.node < 0 || p.plane_d2 > worst()) continue;
    const Node& node = nodes_[p.node];
    const int i = node.point;
    const double dx = xs_[i] - xs;
    const double dy = ys_[i] - ys;
    const double d2 = dx * dx + dy * dy;
    if (i != skip && d2 < worst()) {
      const auto at = std::ranges::upper_bound(best, std::make_pair(d2, i));
      best.insert(at, {d2, i});
      if (static_cast<int>(best.size()) > k) best.pop_back();
    }
    const double diff = node.axis == 0 ? xs - xs_[i] : ys - ys_[i];
    const int near = diff < 0.0 ? node.left : node.right;
    const int far = diff < 0.0 ? node.right : node.left;
    pending.push_back({far, diff * diff});
    pending.push_back({near, 0.0});
  }
  out.clear();
  for (const auto& b : best) out.push_back(b.second);
}

}  // namespace probecal
