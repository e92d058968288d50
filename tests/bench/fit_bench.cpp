// Fit benchmarks. Target (a): order selection by 10-fold cross-validation over orders 1..8 plus
// the final fit of the four surfaces, on 1369 points (37 x 37 pitch/yaw grid, +-18 deg in 1 deg
// steps), in < 50 ms. Also the whole calibration::FitProbeCalibration on a real Aeroprobe file.
#include <stdexcept>
#include <string>

#include <benchmark/benchmark.h>

#include "probecal/calibration/calibration_points.hpp"
#include "probecal/calibration/fit.hpp"
#include "probecal/calibration/pcf_reader.hpp"
#include "probecal/core/surface_fit.hpp"
#include "synthetic_probe.hpp"

namespace probecal::bench {
namespace {

const FitTable& GridTable() {
  static const FitTable table = SphereFitTable(18.0, 1.0, 600.0, 0xf17);
  return table;
}

void CheckPoints(benchmark::State& state, const FitTable& t) {
  if (t.x.size() != 1369) state.SkipWithError("expected 1369 grid points");
  state.counters["points"] = static_cast<double>(t.x.size());
}

void BM_SelectOrdersAndFit(benchmark::State& state) {
  const FitTable& t = GridTable();
  CheckPoints(state, t);
  const SurfaceSamples samples{t.x, t.y, &t.targets};
  const OrderSelectionOptions options;
  for (auto _ : state) {
    const InputScaling scaling = InputScaling::FromData(t.x, t.y);
    auto selection = SelectOrdersByCrossValidation(samples, scaling, options);
    if (!selection) {
      state.SkipWithError(selection.error().message.c_str());
      break;
    }
    auto surfaces = FitPolynomialSurfaces(samples, scaling, selection->orders);
    if (!surfaces) {
      state.SkipWithError(surfaces.error().message.c_str());
      break;
    }
    benchmark::DoNotOptimize(surfaces->data());
  }
}
BENCHMARK(BM_SelectOrdersAndFit)->Unit(benchmark::kMillisecond);

void BM_SelectOrders(benchmark::State& state) {
  const FitTable& t = GridTable();
  CheckPoints(state, t);
  const SurfaceSamples samples{t.x, t.y, &t.targets};
  const InputScaling scaling = InputScaling::FromData(t.x, t.y);
  for (auto _ : state) {
    auto selection = SelectOrdersByCrossValidation(samples, scaling, OrderSelectionOptions{});
    if (!selection) {
      state.SkipWithError(selection.error().message.c_str());
      break;
    }
    benchmark::DoNotOptimize(selection->cv_rmse.data());
  }
}
BENCHMARK(BM_SelectOrders)->Unit(benchmark::kMillisecond);

void BM_FitSurfacesOrder8(benchmark::State& state) {
  const FitTable& t = GridTable();
  CheckPoints(state, t);
  const SurfaceSamples samples{t.x, t.y, &t.targets};
  const InputScaling scaling = InputScaling::FromData(t.x, t.y);
  const int orders[kSurfaceOutputCount] = {8, 8, 8, 8};
  for (auto _ : state) {
    auto surfaces = FitPolynomialSurfaces(samples, scaling, orders);
    if (!surfaces) {
      state.SkipWithError(surfaces.error().message.c_str());
      break;
    }
    benchmark::DoNotOptimize(surfaces->data());
  }
}
BENCHMARK(BM_FitSurfacesOrder8)->Unit(benchmark::kMillisecond);

// One real wind-tunnel file: 490 fit points, 95 validation points (NASA 16328-1 at Mach 0.1).
struct AeroprobeData {
  ProbeDescription probe;
  std::vector<calibration::SpeedData> speeds;
};

const AeroprobeData& Aeroprobe() {
  static const AeroprobeData data = [] {
    const std::string path = std::string(PROBECAL_TEST_DATA_DIR) +
                             "/calibration/aeroprobe-nasa-16328/16328-1/16328-1_M100.csv";
    auto file = calibration::ReadPcfFile(path);
    if (!file) throw std::runtime_error(file.error().ToString());
    AeroprobeData d;
    d.probe = calibration::ProbeFromPcf(*file);
    d.speeds.push_back(calibration::SpeedDataFromPcf(*file, d.probe.ports));
    return d;
  }();
  return data;
}

void BM_FitProbeCalibrationAeroprobe(benchmark::State& state, SurfaceMethod method) {
  const AeroprobeData& d = Aeroprobe();
  state.counters["fit_points"] = static_cast<double>(d.speeds[0].fit.size());
  state.counters["validation_points"] = static_cast<double>(d.speeds[0].validation.size());
  calibration::FitOptions options;
  options.method = method;
  for (auto _ : state) {
    auto result = calibration::FitProbeCalibration(d.probe, d.speeds, options);
    if (!result) {
      state.SkipWithError(result.error().ToString().c_str());
      break;
    }
    benchmark::DoNotOptimize(result->calibration.speeds.data());
  }
}
BENCHMARK_CAPTURE(BM_FitProbeCalibrationAeroprobe, poly, SurfaceMethod::kPolynomial)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FitProbeCalibrationAeroprobe, local, SurfaceMethod::kLocal)
    ->Unit(benchmark::kMillisecond);
// Issue 21's target: the default fit (auto: both methods and the outlier pass) <= 50 ms.
BENCHMARK_CAPTURE(BM_FitProbeCalibrationAeroprobe, auto, SurfaceMethod::kAuto)
    -> Unit(benchmark::kMillisecond);  // NOLINT(whitespace): clang-format splits "auto"

// The same with 10 calibration points' angle labels shifted by 2 deg: the outlier pass flags
// them and both methods are fitted again without them (issue 21's worst case).
void BM_FitProbeCalibrationAeroprobeWithBadPoints(benchmark::State& state) {
  AeroprobeData d = Aeroprobe();
  for (std::size_t i = 0; i < 10; ++i) d.speeds[0].fit.alpha_deg[17 + 47 * i] += 2.0;
  const calibration::FitOptions options;
  for (auto _ : state) {
    auto result = calibration::FitProbeCalibration(d.probe, d.speeds, options);
    if (!result) {
      state.SkipWithError(result.error().ToString().c_str());
      break;
    }
    state.counters["flagged"] = static_cast<double>(result->speeds[0].flagged_fit.size());
    benchmark::DoNotOptimize(result->calibration.speeds.data());
  }
}
BENCHMARK(BM_FitProbeCalibrationAeroprobeWithBadPoints)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace probecal::bench
