// Comparing two calibrations over a common grid of coefficient space (calibration_compare.hpp).
// Per grid point both are evaluated at the chosen speed (interpolated between bracketing speeds
// as apply does); points outside either calibrated cone, or where q would not be positive, are
// left out, and of the rest only the connected region around the smallest cone angle is kept,
// so that islands a polynomial makes when it extrapolates into the corners of the box do not
// count.
#include "probecal/calibration/calibration_compare.hpp"

#include <algorithm>
#include <cmath>
#include <span>

#include "export_common.hpp"
#include "probecal/core/units.hpp"

namespace probecal::calibration {
namespace {

using Values = std::array<double, kSurfaceOutputCount>;

// Which speeds of a calibration are used at a speed value, and with what weight.
struct Blend {
  std::size_t lo = 0, hi = 0;
  double t = 0.0;
  double speed = kNotAvailable;  // the speed actually evaluated (clamped to the range)
};

Blend BlendAt(const ProbeCalibration& c, double s) {
  const std::size_t n = c.speeds.size();
  if (n == 1) return {0, 0, 0.0, c.SpeedValue(c.speeds[0].conditions)};
  std::vector<double> v;
  for (const auto& sp : c.speeds) v.push_back(c.SpeedValue(sp.conditions));
  std::size_t k = 0;
  while (k + 2 < n && s > v[k + 1]) ++k;
  const double t = std::clamp((s - v[k]) / (v[k + 1] - v[k]), 0.0, 1.0);
  return {k, k + 1, t, (1.0 - t) * v[k] + t * v[k + 1]};
}

void EvaluateSpeed(const SpeedCalibration& s, double x, double y, Values& out) {
  if (s.UsesLocal()) s.local->Evaluate(x, y, std::span<double>(out));
  for (int j = 0; j < kSurfaceOutputCount; ++j) {
    if (s.methods[j] == SurfaceMethod::kPolynomial) out[j] = s.surfaces[j].Evaluate(x, y);
  }
}

Values Evaluate(const ProbeCalibration& c, const Blend& b, double x, double y) {
  Values lo{}, hi{};
  EvaluateSpeed(c.speeds[b.lo], x, y, lo);
  if (b.hi == b.lo) return lo;
  EvaluateSpeed(c.speeds[b.hi], x, y, hi);
  for (int j = 0; j < kSurfaceOutputCount; ++j) lo[j] = (1.0 - b.t) * lo[j] + b.t * hi[j];
  return lo;
}

// Coefficient box of the data a speed was fitted on: its input normalisation.
struct Box {
  double x0 = -HUGE_VAL, x1 = HUGE_VAL, y0 = -HUGE_VAL, y1 = HUGE_VAL;
  void Intersect(const InputScaling& s) {
    x0 = std::max(x0, s.centre[0] - s.half_range[0]);
    x1 = std::min(x1, s.centre[0] + s.half_range[0]);
    y0 = std::max(y0, s.centre[1] - s.half_range[1]);
    y1 = std::min(y1, s.centre[1] + s.half_range[1]);
  }
  void Intersect(const SpeedCalibration& s) {
    if (s.UsesLocal()) Intersect(s.local->scaling());
    if (s.UsesPolynomials()) {
      for (const auto& p : s.surfaces) Intersect(p.scaling);
    }
  }
};

double ConeDeg(double alpha_deg, double beta_deg) {
  const double ta = std::tan(units::DegToRad(alpha_deg));
  const double tb = std::tan(units::DegToRad(beta_deg));
  return units::RadToDeg(std::atan(std::sqrt(ta * ta + tb * tb)));
}

// Middle of [max(lo), min(hi)] over the calibrations' speed ranges (single speeds have none).
double DefaultSpeed(const ProbeCalibration& a, const ProbeCalibration& b) {
  double lo = -HUGE_VAL, hi = HUGE_VAL;
  for (const ProbeCalibration* c : {&a, &b}) {
    const double first = c->SpeedValue(c->speeds.front().conditions);
    const double last = c->SpeedValue(c->speeds.back().conditions);
    if (!std::isfinite(first) || !std::isfinite(last)) continue;
    lo = std::max(lo, first);
    hi = std::min(hi, last);
  }
  return std::isfinite(lo) && std::isfinite(hi) ? 0.5 * (lo + hi) : kNotAvailable;
}

DifferenceStats Summarise(const std::vector<ComparePoint>& points, double ComparePoint::*member) {
  DifferenceStats s;
  double sum = 0.0, sum2 = 0.0, worst = -1.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double d = points[i].*member;
    sum += d;
    sum2 += d * d;
    if (std::abs(d) > worst) {
      worst = std::abs(d);
      s.max_index = i;
    }
  }
  const auto n = static_cast<double>(points.size());
  s.rmse = std::sqrt(sum2 / n);
  s.max_abs = worst;
  s.bias = sum / n;
  return s;
}

}  // namespace

Result<CompareReport> CompareCalibrations(const ProbeCalibration& a, const ProbeCalibration& b,
                                          const CompareOptions& options) {
  if (options.grid < 3 || options.grid > 1001) {
    return MakeError(ErrorCode::kInvalidArgument, "compare: grid must lie in 3..1001");
  }
  if (options.max_cone_deg && !(*options.max_cone_deg > 0.0 && *options.max_cone_deg < 90.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "compare: max_cone_deg must lie in (0, 90)");
  }
  for (const ProbeCalibration* c : {&a, &b}) {
    if (auto ok = c->Validate(); !ok) return std::unexpected(ok.error());
  }
  if (a.coefficients != b.coefficients) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "compare: the calibrations use different coefficient definitions (" +
                         std::string(ToString(a.coefficients)) + ", " +
                         std::string(ToString(b.coefficients)) +
                         "), so equal coefficients mean different pressures");
  }
  if (a.speed_variable != b.speed_variable && (a.speeds.size() > 1 || b.speeds.size() > 1)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "compare: multi-speed calibrations interpolate in different speed variables");
  }
  const double speed = options.speed ? *options.speed : DefaultSpeed(a, b);
  if (options.speed && !std::isfinite(speed)) {
    return MakeError(ErrorCode::kInvalidArgument, "compare: speed must be finite");
  }
  const Blend ba = BlendAt(a, speed), bb = BlendAt(b, speed);
  CompareReport r;
  r.speed_a = ba.speed;
  r.speed_b = bb.speed;
  r.grid = options.grid;
  Box box;
  double cone = 90.0;
  for (auto [c, bl] : {std::pair{&a, &ba}, std::pair{&b, &bb}}) {
    for (std::size_t k : {bl->lo, bl->hi}) {
      box.Intersect(c->speeds[k]);
      cone = std::min(cone, c->speeds[k].max_cone_deg);
    }
  }
  r.max_cone_deg = options.max_cone_deg.value_or(cone);
  if (!(box.x0 < box.x1 && box.y0 < box.y1)) {
    return MakeError(ErrorCode::kNumerical,
                     "compare: the calibrations share no range of coefficients");
  }
  r.cp_yaw_range = {box.x0, box.x1};
  r.cp_pitch_range = {box.y0, box.y1};

  // Evaluate the grid; `inside` marks points within both cones with positive q.
  const auto g = static_cast<std::size_t>(options.grid);
  std::vector<ComparePoint> grid(g * g);
  std::vector<char> inside(g * g, 0);
  std::vector<double> cone_a(g * g, HUGE_VAL);
  for (std::size_t j = 0; j < g; ++j) {
    for (std::size_t i = 0; i < g; ++i) {
      const double x =
          box.x0 + (box.x1 - box.x0) * static_cast<double>(i) / static_cast<double>(g - 1);
      const double y =
          box.y0 + (box.y1 - box.y0) * static_cast<double>(j) / static_cast<double>(g - 1);
      const Values va = Evaluate(a, ba, x, y), vb = Evaluate(b, bb, x, y);
      // q = D (1 - Cp_total + Cp_static) with the same denominator D for both.
      const double qa = 1.0 - va[2] + va[3], qb = 1.0 - vb[2] + vb[3];
      ComparePoint& p = grid[j * g + i];
      p = {.cp_yaw = x,
           .cp_pitch = y,
           .alpha_deg = va[0],
           .beta_deg = va[1],
           .d_alpha_deg = vb[0] - va[0],
           .d_beta_deg = vb[1] - va[1],
           .d_cp_total = vb[2] - va[2],
           .d_cp_static = vb[3] - va[3],
           .q_rel = qb / qa - 1.0};
      const double ca = ConeDeg(va[0], va[1]), cb = ConeDeg(vb[0], vb[1]);
      const bool finite = std::isfinite(ca) && std::isfinite(cb) && std::isfinite(p.q_rel);
      inside[j * g + i] =
          finite && qa > 0.0 && qb > 0.0 && ca <= r.max_cone_deg && cb <= r.max_cone_deg;
      if (inside[j * g + i]) cone_a[j * g + i] = ca;
    }
  }
  // Keep the 4-connected region of `inside` around the smallest cone angle of A.
  const auto seed = static_cast<std::size_t>(std::ranges::min_element(cone_a) - cone_a.begin());
  if (!inside[seed]) {
    return MakeError(ErrorCode::kNumerical,
                     "compare: no grid point lies within both calibrated cones");
  }
  std::vector<char> keep(g * g, 0);
  std::vector<std::size_t> stack = {seed};
  keep[seed] = 1;
  while (!stack.empty()) {
    const std::size_t k = stack.back();
    stack.pop_back();
    const std::size_t i = k % g, j = k / g;
    const std::size_t next[4] = {i > 0 ? k - 1 : k, i + 1 < g ? k + 1 : k, j > 0 ? k - g : k,
                                 j + 1 < g ? k + g : k};
    for (std::size_t n : next) {
      if (inside[n] && !keep[n]) {
        keep[n] = 1;
        stack.push_back(n);
      }
    }
  }
  for (std::size_t k = 0; k < g * g; ++k) {
    if (keep[k]) r.points.push_back(grid[k]);
  }
  r.alpha_deg = Summarise(r.points, &ComparePoint::d_alpha_deg);
  r.beta_deg = Summarise(r.points, &ComparePoint::d_beta_deg);
  r.cp_total = Summarise(r.points, &ComparePoint::d_cp_total);
  r.cp_static = Summarise(r.points, &ComparePoint::d_cp_static);
  r.q_rel = Summarise(r.points, &ComparePoint::q_rel);
  return r;
}

std::string ComparePointsCsv(const CompareReport& report) {
  using export_format::FormatDouble;
  std::string out =
      "cp_yaw,cp_pitch,alpha_deg,beta_deg,d_alpha_deg,d_beta_deg,d_cp_total,d_cp_static,q_rel\n";
  for (const ComparePoint& p : report.points) {
    for (double v : {p.cp_yaw, p.cp_pitch, p.alpha_deg, p.beta_deg, p.d_alpha_deg, p.d_beta_deg,
                     p.d_cp_total, p.d_cp_static}) {
      out += FormatDouble(v);
      out += ',';
    }
    out += FormatDouble(p.q_rel);
    out += '\n';
  }
  return out;
}

}  // namespace probecal::calibration
