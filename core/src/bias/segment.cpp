// The calibration segment of the bias correction (bias_correction.hpp): given, or the longest
// stretch of steady ground speed, with its direction changes counted.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include <Eigen/Dense>

#include "probecal/core/bias/bias_correction.hpp"
#include "probecal/core/bias/objectives.hpp"

namespace probecal::bias {
namespace {

std::string Format(const char* format, double a, double b = 0.0, double c = 0.0) {
  char text[200];
  std::snprintf(text, sizeof text, format, a, b, c);
  return text;
}

// Sign changes of v (ignoring |v| < 1 m/s).
int DirectionChanges(std::span<const double> v) {
  int changes = 0, last = 0;
  for (double x : v) {
    if (!(std::abs(x) >= 1.0)) continue;
    const int s = x > 0.0 ? 1 : -1;
    if (last != 0 && s != last) ++changes;
    last = s;
  }
  return changes;
}

int SegmentDirectionChanges(const flight::AlignedFlight& a, std::size_t begin, std::size_t end) {
  const std::span<const double> e(a.ve.data() + begin, end - begin);
  const std::span<const double> n(a.vn.data() + begin, end - begin);
  const Conditioning c = ChooseConditioning(e, n);
  return DirectionChanges(c.axis == "east" ? e : n);
}

double Median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// The wind a circling aircraft flies in, roughly: at constant airspeed its ground velocity lies on
// a circle centred on the wind (Kasa's algebraic circle fit to every 10th sample). False when the
// headings do not go round (a straight flight) or the fit is degenerate.
bool FitGroundVelocityCircle(const flight::AlignedFlight& a, double& east, double& north) {
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  std::array<bool, 4> quadrant{};
  std::size_t used = 0;
  for (std::size_t i = 0; i < a.size(); i += 10) {
    const double x = a.ve[i], y = a.vn[i];
    if (!std::isfinite(x) || !std::isfinite(y) || std::hypot(x, y) < 3.0) continue;
    quadrant[(x >= 0.0 ? 0 : 1) + (y >= 0.0 ? 0 : 2)] = true;
    const Eigen::Vector3d row(x, y, 1.0);
    ata += row * row.transpose();
    atb += row * -(x * x + y * y);
    ++used;
  }
  if (used < 30 || !(quadrant[0] && quadrant[1] && quadrant[2] && quadrant[3])) return false;
  const Eigen::Vector3d d = ata.ldlt().solve(atb);
  east = -0.5 * d[0];
  north = -0.5 * d[1];
  const double r2 = east * east + north * north - d[2];
  return std::isfinite(r2) && r2 > 9.0 && std::hypot(east, north) < std::sqrt(r2);
}

// |ground velocity - wind| (an airspeed, when the circle fit worked; else the ground speed)
// averaged over a centred window of `window` samples (NaN samples left out).
std::vector<double> RunningMeanSpeed(const flight::AlignedFlight& a, std::size_t window,
                                     double wind_east, double wind_north) {
  const std::size_t n = a.size();
  std::vector<double> sum(n + 1, 0.0), count(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double g = std::hypot(a.ve[i] - wind_east, a.vn[i] - wind_north);
    const bool ok = std::isfinite(g);
    sum[i + 1] = sum[i] + (ok ? g : 0.0);
    count[i + 1] = count[i] + (ok ? 1.0 : 0.0);
  }
  std::vector<double> out(n);
  const std::size_t half = window / 2;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t lo = i > half ? i - half : 0, hi = std::min(n, i + half + 1);
    const double c = count[hi] - count[lo];
    out[i] = c > 0.0 ? (sum[hi] - sum[lo]) / c : std::numeric_limits<double>::quiet_NaN();
  }
  return out;
}

}  // namespace

Result<SegmentReport> ChooseSegment(const flight::AlignedFlight& a,
                                    const BiasCorrectionOptions& o) {
  const std::size_t n = a.size();
  if (n < 2 || !(a.output_rate_hz > 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument, "bias: the aligned flight is empty");
  }
  const double rate = a.output_rate_hz;
  SegmentReport s;
  if (o.segment_s) {
    const double t_end = static_cast<double>(n - 1) / rate;
    if ((*o.segment_s)[0] >= t_end) {
      return MakeError(ErrorCode::kInvalidArgument,
                       Format("bias: the segment starts at %.1f s, after the flight's end (%.1f s)",
                              (*o.segment_s)[0], t_end));
    }
    s.begin = static_cast<std::size_t>(std::lround((*o.segment_s)[0] * rate));
    s.end = std::min(n, static_cast<std::size_t>(std::lround((*o.segment_s)[1] * rate)));
    s.reason = "given";
  } else {
    // Steady speed through the air, not climbing or sinking fast: no take-off, landing or dash.
    // The ground speed of a circling aircraft swings by twice the wind every lap, which is what
    // the correction needs, not a change of flight: the speed is taken relative to the wind of
    // a circle fit to the ground velocity, and averaged over 30 s.
    double wind_e = 0.0, wind_n = 0.0;
    const bool airspeed = FitGroundVelocityCircle(a, wind_e, wind_n);
    if (!airspeed) wind_e = wind_n = 0.0;
    const std::vector<double> gs =
        RunningMeanSpeed(a, static_cast<std::size_t>(30.0 * rate), wind_e, wind_n);
    std::vector<double> finite;
    for (double g : gs) {
      if (std::isfinite(g)) finite.push_back(g);
    }
    const double median = Median(finite);
    if (!(median > 3.0)) {
      return MakeError(ErrorCode::kInvalidArgument,
                       "bias: no segment in flight (median speed below 3 m/s); give "
                       "--segment T0:T1");
    }
    const auto gap = static_cast<std::size_t>(2.0 * rate);
    std::size_t best_begin = 0, best_end = 0, run_begin = 0, last_steady = 0;
    bool in_run = false;
    for (std::size_t i = 0; i <= n; ++i) {
      const bool steady =
          i < n && std::abs(gs[i] - median) <= 0.25 * median && std::abs(a.vd[i]) < 3.0;
      if (steady) {
        if (!in_run || i - last_steady > gap) run_begin = i;
        in_run = true;
        last_steady = i;
      }
      if (in_run && (i == n || (!steady && i - last_steady > gap))) {
        if (last_steady + 1 - run_begin > best_end - best_begin) {
          best_begin = run_begin;
          best_end = last_steady + 1;
        }
        in_run = false;
      }
    }
    const auto trim = static_cast<std::size_t>(5.0 * rate);
    if (best_end > best_begin + 2 * trim) {
      best_begin += trim;
      best_end -= trim;
    }
    s.begin = best_begin;
    s.end = best_end;
    s.reason = airspeed ? Format(
                              "automatic: the longest stretch of steady airspeed (30 s means of "
                              "|ground velocity - wind (%.1f, %.1f) m/s E, N| within %.1f m/s +- "
                              "25 %%, |vertical| < 3 m/s), 5 s trimmed at each end",
                              wind_e, wind_n, median)
                        : Format(
                              "automatic: the longest stretch of steady ground speed (30 s means "
                              "within %.1f m/s +- 25 %%, |vertical| < 3 m/s; the track does not "
                              "go round), 5 s trimmed at each end",
                              median);
  }
  s.t0_s = static_cast<double>(s.begin) / rate;
  s.t1_s = static_cast<double>(s.end) / rate;
  if (s.end <= s.begin || s.t1_s - s.t0_s < o.min_segment_s) {
    return MakeError(ErrorCode::kInvalidArgument,
                     Format("bias: the segment %.1f-%.1f s is shorter than min_segment_s (%.0f s)",
                            s.t0_s, s.t1_s, o.min_segment_s));
  }
  s.direction_changes = SegmentDirectionChanges(a, s.begin, s.end);
  return s;
}

}  // namespace probecal::bias
