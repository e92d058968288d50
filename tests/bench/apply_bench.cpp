// Apply benchmarks. Target (b): probecal::ApplyCalibration with order-5 surfaces on one speed at
// >= 10 million samples per second on one core, over 1,000,000 samples. Order 8, a cache-resident
// run, a two-speed calibration (interpolation in Mach) and per-sample ambient columns are reported
// for information.
#include <vector>

#include <benchmark/benchmark.h>

#include "probecal/core/apply_calibration.hpp"
#include "synthetic_probe.hpp"

namespace probecal::bench {
namespace {

constexpr std::size_t kSamples = 1'000'000;
constexpr double kFlightQ = 600.0;  // Pa, about 31 m/s at sea level

const PressureColumns& FlightPressures() {
  static const PressureColumns p = SpherePressures(kSamples, kFlightQ, 0xa991);
  return p;
}

void RunApply(benchmark::State& state, const ProbeCalibration& cal, const PressureSeries& series) {
  for (auto _ : state) {
    auto solution = ApplyCalibration(cal, series);
    if (!solution) {
      state.SkipWithError(solution.error().message.c_str());
      break;
    }
    benchmark::DoNotOptimize(solution->alpha_deg.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(series.size()));
}

// Argument: surface order; one speed at the flight q.
void BM_ApplySingleSpeed(benchmark::State& state) {
  const ProbeCalibration cal = SphereCalibration(static_cast<int>(state.range(0)), {kFlightQ});
  RunApply(state, cal, FlightPressures().Series());
}
BENCHMARK(BM_ApplySingleSpeed)->ArgName("order")->Arg(5)->Arg(8)->Unit(benchmark::kMillisecond);

// Target (b) as a streaming pipeline runs it: one FlowSolution reused from call to call, so its
// memory is allocated once instead of being page-faulted in afresh (88 MB) by every call.
void BM_ApplySingleSpeedReusedOutput(benchmark::State& state) {
  const ProbeCalibration cal = SphereCalibration(static_cast<int>(state.range(0)), {kFlightQ});
  const PressureSeries series = FlightPressures().Series();
  FlowSolution out;
  for (auto _ : state) {
    if (auto ok = ApplyCalibrationInto(cal, series, {}, out); !ok) {
      state.SkipWithError(ok.error().message.c_str());
      break;
    }
    benchmark::DoNotOptimize(out.alpha_deg.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(series.size()));
}
BENCHMARK(BM_ApplySingleSpeedReusedOutput)
    ->ArgName("order")
    ->Arg(5)
    ->Arg(8)
    ->Unit(benchmark::kMillisecond);

// Order 5 on 4096 samples: inputs and outputs stay in cache and the output memory is reused from
// the heap, so this is the arithmetic alone, without the page faults of 88 MB of fresh output.
void BM_ApplySingleSpeedInCache(benchmark::State& state) {
  const ProbeCalibration cal = SphereCalibration(5, {kFlightQ});
  static const PressureColumns p = SpherePressures(4096, kFlightQ, 0xcac4e);
  RunApply(state, cal, p.Series());
}
BENCHMARK(BM_ApplySingleSpeedInCache)->Unit(benchmark::kMicrosecond);

// Two speeds bracketing the flight q: per-sample interpolation in Mach (fixed-point iteration).
void BM_ApplyTwoSpeeds(benchmark::State& state) {
  const ProbeCalibration cal =
      SphereCalibration(static_cast<int>(state.range(0)), {0.6 * kFlightQ, 1.4 * kFlightQ});
  RunApply(state, cal, FlightPressures().Series());
}
BENCHMARK(BM_ApplyTwoSpeeds)->ArgName("order")->Arg(5)->Unit(benchmark::kMillisecond);

// One speed, order 5, with per-sample reference pressure, temperature and humidity columns.
void BM_ApplySingleSpeedAmbientColumns(benchmark::State& state) {
  const ProbeCalibration cal = SphereCalibration(5, {kFlightQ});
  const PressureColumns& p = FlightPressures();
  std::vector<double> reference(kSamples), temperature(kSamples), humidity(kSamples);
  for (std::size_t i = 0; i < kSamples; ++i) {
    const double t = static_cast<double>(i) / kSamples;  // a slow climb
    reference[i] = 101325.0 - 2000.0 * t;
    temperature[i] = 288.15 - 1.3 * t;
    humidity[i] = 40.0 + 10.0 * t;
  }
  PressureSeries series = p.Series();
  series.reference_pressure = reference;
  series.temperature_k = temperature;
  series.relative_humidity = humidity;
  RunApply(state, cal, series);
}
BENCHMARK(BM_ApplySingleSpeedAmbientColumns)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace probecal::bench
