// Wind and clock-offset errors against a synthetic flight's truth (truth_check.hpp).
#include "probecal/core/flight/truth_check.hpp"

#include <cmath>

#include "probecal/core/signal/resample.hpp"

namespace probecal::flight {
namespace {

struct Accumulator {
  double sum = 0.0, sum_sq = 0.0;
  std::size_t n = 0;
  void Add(double e) {
    sum += e;
    sum_sq += e * e;
    ++n;
  }
  [[nodiscard]] ComponentError Result() const {
    if (n == 0) return {};
    return {std::sqrt(sum_sq / static_cast<double>(n)), sum / static_cast<double>(n)};
  }
};

const sim::ClockTruth* FindClock(const sim::TruthFile& t, std::string_view sensor) {
  for (const sim::ClockTruth& c : t.clocks) {
    if (c.sensor == sensor) return &c;
  }
  return nullptr;
}

}  // namespace

Result<TruthComparison> CompareWithTruth(const WindSeries& wind, const AlignedFlight& aligned,
                                         const sim::TruthFile& truth, double skip_edges_s) {
  const sim::FlightTruth& t = truth.truth;
  if (t.size() < 2) return MakeError(ErrorCode::kInvalidArgument, "truth: fewer than 2 rows");
  signal::ResampleOptions o;
  o.max_gap_s = 1.0;
  auto e = signal::ResampleCubic(t.time_unix_s, t.wind_east, wind.time_unix_s, o);
  auto n = signal::ResampleCubic(t.time_unix_s, t.wind_north, wind.time_unix_s, o);
  auto u = signal::ResampleCubic(t.time_unix_s, t.wind_up, wind.time_unix_s, o);
  if (!e || !n || !u) return MakeError(ErrorCode::kInvalidArgument, "truth: times not increasing");
  TruthComparison c;
  Accumulator ae, an, au, as;
  const double from = wind.time_unix_s.empty() ? 0.0 : wind.time_unix_s.front() + skip_edges_s;
  const double to = wind.time_unix_s.empty() ? 0.0 : wind.time_unix_s.back() - skip_edges_s;
  for (std::size_t i = 0; i < wind.size(); ++i) {
    const double ti = wind.time_unix_s[i];
    if (ti < from || ti > to) continue;
    const double de = wind.eastward[i] - (*e)[i];
    const double dn = wind.northward[i] - (*n)[i];
    const double du = wind.upward[i] - (*u)[i];
    const double ds = wind.speed[i] - std::hypot((*e)[i], (*n)[i]);
    if (!std::isfinite(de) || !std::isfinite(dn) || !std::isfinite(du)) continue;
    ae.Add(de);
    an.Add(dn);
    au.Add(du);
    as.Add(ds);
  }
  c.samples = ae.n;
  c.east = ae.Result();
  c.north = an.Result();
  c.up = au.Result();
  c.speed = as.Result();
  // Offsets: reference = stream + offset(stream), and each clock reads r0 + (1 + d) (t - t0),
  // so at the true time t of a stream reading s, the true offset is R_ref(t) - s.
  const sim::ClockTruth* reference = FindClock(truth, "autopilot");
  for (const ClockOffset& found : aligned.offsets) {
    const sim::ClockTruth* clock = FindClock(truth, found.stream);
    if (!reference || !clock || !std::isfinite(found.offset_s)) continue;
    const auto true_offset = [&](double s) {
      const double since = (s - clock->reading_at_start_s) / (1.0 + 1e-6 * clock->drift_ppm);
      return reference->reading_at_start_s + (1.0 + 1e-6 * reference->drift_ppm) * since - s;
    };
    OffsetError oe;
    oe.stream = found.stream;
    oe.found_s = found.offset_s;
    oe.true_s = true_offset(found.centre_s);
    oe.error_s = oe.found_s - oe.true_s;
    oe.uncertainty_s = found.uncertainty_s;
    const double scale_true =
        (1.0 + 1e-6 * reference->drift_ppm) / (1.0 + 1e-6 * clock->drift_ppm) - 1.0;
    oe.drift_error_ppm = found.drift_ppm - 1e6 * scale_true;
    double worst = 0.0;
    if (!aligned.time_s.empty()) {
      for (double r : {aligned.time_s.front(), aligned.time_s.back()}) {
        const double s = found.ToStream(r);
        worst = std::max(worst, std::abs(found.ToReference(s) - s - true_offset(s)));
      }
    }
    oe.max_error_s = std::max(worst, std::abs(oe.error_s));
    c.offsets.push_back(oe);
  }
  return c;
}

}  // namespace probecal::flight
