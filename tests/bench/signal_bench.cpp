// Speed of the flight-side signal tools at flight sizes: a 20 min probe stream at 1 kHz
// (1.2 M samples per hole, five holes) resampled anti-aliased to 200 Hz; the lag between two
// 20 min series at 200 Hz (240 k samples) with a 10 s lag bound; the wind equation over 240 k
// samples.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "probecal/core/signal/decimation.hpp"
#include "probecal/core/signal/lag.hpp"
#include "probecal/core/wind/wind.hpp"

namespace {

using namespace probecal;

constexpr std::size_t kProbeSamples = 1'200'000;  // 20 min at 1 kHz
constexpr std::size_t kOutputSamples = 240'000;   // 20 min at 200 Hz

// Smooth random series: first-order low-pass of white noise plus a slow swing.
std::vector<double> Series(std::size_t n, double dt, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> x(n);
  double state = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    state = 0.97 * state + 0.24 * normal(rng);
    x[i] = 120.0 + 30.0 * std::sin(0.25 * dt * static_cast<double>(i)) + state;
  }
  return x;
}

std::vector<double> Times(std::size_t n, double t0, double dt) {
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = t0 + dt * static_cast<double>(i);
  return t;
}

void BM_AntiAliasResample(benchmark::State& state) {
  const auto t_in = Times(kProbeSamples, 0.37e-3, 1e-3);
  const auto x = Series(kProbeSamples, 1e-3, 1);
  const auto t_out = Times(kOutputSamples, 0.0, 5e-3);
  for (auto _ : state) {
    auto y = signal::AntiAliasResample(t_in, x, t_out);
    benchmark::DoNotOptimize(y);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kProbeSamples));
}
BENCHMARK(BM_AntiAliasResample)->Unit(benchmark::kMillisecond);

// The five hole pressures through one designed filter.
void BM_AntiAliasResampleFiveChannels(benchmark::State& state) {
  const auto t_in = Times(kProbeSamples, 0.37e-3, 1e-3);
  std::vector<std::vector<double>> holes;
  for (unsigned c = 0; c < 5; ++c) holes.push_back(Series(kProbeSamples, 1e-3, 10 + c));
  const auto t_out = Times(kOutputSamples, 0.0, 5e-3);
  std::vector<double> y(kOutputSamples);
  for (auto _ : state) {
    signal::DecimationOptions options;
    options.input_rate_hz = 1000.0;
    auto resampler = signal::AntiAliasResampler::Create(options);
    for (const auto& x : holes) {
      auto s = resampler->Apply(t_in, x, t_out, y);
      benchmark::DoNotOptimize(s);
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * 5 * kProbeSamples));
}
BENCHMARK(BM_AntiAliasResampleFiveChannels)->Unit(benchmark::kMillisecond);

// Argument 0: no NaN (running-sum path); 1: a dropout of NaN (masked path, six correlations).
void BM_EstimateLag(benchmark::State& state) {
  const auto reference = Series(kOutputSamples + 700, 5e-3, 2);
  std::vector<double> a(reference.begin() + 700, reference.end());
  std::vector<double> b(reference.begin(), reference.begin() + kOutputSamples);  // 3.5 s late
  if (state.range(0) == 1) {
    for (std::size_t i = 50'000; i < 50'400; ++i) a[i] = NAN;
  }
  signal::LagOptions options;
  options.max_lag_s = 10.0;
  for (auto _ : state) {
    auto e = signal::EstimateLag(a, b, 5e-3, options);
    if (!e) state.SkipWithError(e.error().message.c_str());
    benchmark::DoNotOptimize(e);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kOutputSamples));
}
BENCHMARK(BM_EstimateLag)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_ComputeWind(benchmark::State& state) {
  const std::size_t n = kOutputSamples;
  std::vector<double> vn(n), ve(n), vd(n), yaw(n), pitch(n), roll(n), p(n), q(n), r(n), u(n), v(n),
      w(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 5e-3 * static_cast<double>(i);
    yaw[i] = std::fmod(14.4 * t, 360.0);  // a 25 s orbit
    pitch[i] = 3.0 + std::sin(0.3 * t);
    roll[i] = 25.0 + 2.0 * std::sin(0.7 * t);
    vn[i] = 18.0 * std::cos(yaw[i] * 0.01745);
    ve[i] = 18.0 * std::sin(yaw[i] * 0.01745);
    vd[i] = 0.1 * std::sin(t);
    p[i] = 0.01;
    q[i] = 0.1;
    r[i] = 0.25;
    u[i] = 18.5;
    v[i] = 0.4;
    w[i] = 0.9;
  }
  wind::WindInputs in;
  in.vn = vn, in.ve = ve, in.vd = vd, in.yaw_deg = yaw, in.pitch_deg = pitch, in.roll_deg = roll;
  in.p_rad_s = p, in.q_rad_s = q, in.r_rad_s = r, in.u = u, in.v = v, in.w = w;
  in.lever_arm_m = {0.6, 0.0, 0.05};
  in.mounting.pitch_deg = -2.0;
  wind::WindOutputs out;
  for (auto _ : state) {
    auto s = wind::ComputeWind(in, out);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(out.from_direction_deg.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
}
BENCHMARK(BM_ComputeWind)->Unit(benchmark::kMillisecond);

}  // namespace
