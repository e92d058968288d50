#include "probecal/core/signal/resample.hpp"

#include <cmath>
#include <limits>

#include "interval_locator.hpp"
#include "text.hpp"

namespace probecal::signal {
namespace {

using detail::Str;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Knots and values with the validity of each interval (finite ends, not a gap).
struct Knots {
  std::span<const double> t, x;
  double max_gap_s;

  [[nodiscard]] bool IntervalOk(std::size_t j) const {
    return std::isfinite(x[j]) && std::isfinite(x[j + 1]) && t[j + 1] - t[j] <= max_gap_s;
  }

  // Slope at knot i from the usable neighbours (intervals i-1 and i).
  [[nodiscard]] double Slope(std::size_t i) const {
    const std::size_t n = t.size();
    const bool left = i > 0 && IntervalOk(i - 1);
    const bool right = i + 1 < n && IntervalOk(i);
    if (left && right) {
      const double h0 = t[i] - t[i - 1], h1 = t[i + 1] - t[i];
      const double s0 = (x[i] - x[i - 1]) / h0, s1 = (x[i + 1] - x[i]) / h1;
      return (h1 * s0 + h0 * s1) / (h0 + h1);
    }
    if (right) {  // one-sided towards i+1 (and i+2 when usable)
      const double h0 = t[i + 1] - t[i], s0 = (x[i + 1] - x[i]) / h0;
      if (i + 2 < n && IntervalOk(i + 1)) {
        const double h1 = t[i + 2] - t[i + 1], s1 = (x[i + 2] - x[i + 1]) / h1;
        return ((2.0 * h0 + h1) * s0 - h0 * s1) / (h0 + h1);
      }
      return s0;
    }
    if (left) {  // one-sided towards i-1 (and i-2)
      const double h1 = t[i] - t[i - 1], s1 = (x[i] - x[i - 1]) / h1;
      if (i >= 2 && IntervalOk(i - 2)) {
        const double h0 = t[i - 1] - t[i - 2], s0 = (x[i - 1] - x[i - 2]) / h0;
        return ((2.0 * h1 + h0) * s1 - h1 * s0) / (h0 + h1);
      }
      return s1;
    }
    return 0.0;
  }
};

}  // namespace

Status ResampleOptions::Validate() const {
  if (!(max_gap_s > 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     Str("resample: max_gap_s must be > 0 (got ", max_gap_s, ")"));
  }
  return {};
}

Status CheckIncreasingTimes(std::span<const double> t, const char* what) {
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i])) {
      return MakeError(ErrorCode::kInvalidArgument,
                       Str(what, "[", i, "] is not a finite time (", t[i], ")"));
    }
    if (i > 0 && !(t[i] > t[i - 1])) {
      return MakeError(
          ErrorCode::kInvalidArgument,
          Str(what, "[", i, "] = ", t[i], " does not increase (previous ", t[i - 1], ")"));
    }
  }
  return {};
}

Status ResampleCubicInto(std::span<const double> t_in, std::span<const double> x_in,
                         std::span<const double> t_out, const ResampleOptions& options,
                         std::span<double> out) {
  if (auto s = options.Validate(); !s) return s;
  if (t_in.size() != x_in.size()) {
    return MakeError(ErrorCode::kInvalidArgument,
                     Str("resample: ", t_in.size(), " input times but ", x_in.size(), " values"));
  }
  if (t_in.size() < 2) {
    return MakeError(ErrorCode::kInvalidArgument, "resample: need at least two input samples");
  }
  if (out.size() != t_out.size()) {
    return MakeError(ErrorCode::kInvalidArgument, "resample: output span and t_out differ");
  }
  if (!options.input_times_checked) {
    if (auto s = CheckIncreasingTimes(t_in, "t_in"); !s) return s;
  }

  const Knots k{t_in, x_in, options.max_gap_s};
  detail::IntervalLocator locate(t_in);
  // The slopes of the current interval are cached: increasing queries compute each once.
  std::ptrdiff_t cached = -1;
  double m0 = 0.0, m1 = 0.0;
  for (std::size_t i = 0; i < t_out.size(); ++i) {
    const std::ptrdiff_t js = locate.Find(t_out[i]);
    if (js < 0) {
      out[i] = kNaN;
      continue;
    }
    const auto j = static_cast<std::size_t>(js);
    if (!k.IntervalOk(j)) {  // a knot at the start of a gap keeps its value
      out[i] = t_out[i] == t_in[j] ? x_in[j] : kNaN;
      continue;
    }
    if (js != cached) {
      m0 = k.Slope(j);
      m1 = k.Slope(j + 1);
      cached = js;
    }
    const double h = t_in[j + 1] - t_in[j];
    const double u = (t_out[i] - t_in[j]) / h;
    const double u2 = u * u, u3 = u2 * u;
    const double h00 = 2.0 * u3 - 3.0 * u2 + 1.0, h10 = u3 - 2.0 * u2 + u;
    const double h01 = -2.0 * u3 + 3.0 * u2, h11 = u3 - u2;
    out[i] = h00 * x_in[j] + h10 * h * m0 + h01 * x_in[j + 1] + h11 * h * m1;
  }
  return {};
}

Result<std::vector<double>> ResampleCubic(std::span<const double> t_in,
                                          std::span<const double> x_in,
                                          std::span<const double> t_out,
                                          const ResampleOptions& options) {
  std::vector<double> out(t_out.size());
  if (auto s = ResampleCubicInto(t_in, x_in, t_out, options, out); !s) {
    return std::unexpected(s.error());
  }
  return out;
}

void UnwrapDegrees(std::span<double> a) {
  double offset = 0.0, previous = kNaN;
  for (double& v : a) {
    if (!std::isfinite(v)) continue;
    if (std::isfinite(previous)) {
      const double step = v - previous;
      offset -= 360.0 * std::round(step / 360.0);
    }
    previous = v;
    v += offset;
  }
}

double WrapDegrees(double angle_deg, AngleRange range) {
  if (!std::isfinite(angle_deg)) return angle_deg;
  double w = std::fmod(angle_deg, 360.0);  // (-360, 360)
  if (range == AngleRange::kZeroTo360) {
    if (w < 0.0) w += 360.0;
    if (w >= 360.0) w = 0.0;
  } else {
    if (w >= 180.0) w -= 360.0;
    if (w < -180.0) w += 360.0;
    if (w >= 180.0) w = -180.0;
  }
  return w;
}

Result<std::vector<double>> ResampleCubicAngleDeg(std::span<const double> t_in,
                                                  std::span<const double> x_in_deg,
                                                  std::span<const double> t_out,
                                                  const ResampleOptions& options) {
  std::vector<double> unwrapped(x_in_deg.begin(), x_in_deg.end());
  UnwrapDegrees(unwrapped);
  auto out = ResampleCubic(t_in, unwrapped, t_out, options);
  if (!out) return out;
  for (double& v : *out) v = WrapDegrees(v, options.angle_range);
  return out;
}

}  // namespace probecal::signal
