// Speed of the synthetic flight (core/src/sim): a 20-minute flight with 1 kHz DAQ and 200 Hz INS,
// laminar and turbulent (768 Fourier modes). Release build; see docs/PERFORMANCE.md.
#include <benchmark/benchmark.h>

#include "probecal/core/sim/synthetic_flight.hpp"

namespace {

void BM_SimulateFlight20Min(benchmark::State& state) {
  probecal::sim::FlightSimulationOptions o;
  o.duration_s = 1200.0;
  o.trajectory.kind = probecal::sim::TrajectoryKind::kSteppedOrbits;
  o.trajectory.levels = {{20.0, 400.0}, {120.0, 400.0}, {20.0, 200.0}};
  o.wind.turbulence.enabled = state.range(0) != 0;
  o.biases = probecal::sim::BiasOptions::Paper000();
  for (auto _ : state) {
    auto f = probecal::sim::SimulateFlight(o);
    if (!f) state.SkipWithError(f.error().message.c_str());
    benchmark::DoNotOptimize(f);
  }
  state.counters["daq_samples"] = 1200.0 * 1000.0;
}
BENCHMARK(BM_SimulateFlight20Min)
    ->Arg(0)
    ->Arg(1)
    ->ArgNames({"turbulent"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
