// DataFlash reader throughput on the real ArduPlane logs (target: >= 500 MB/s,
// docs/PERFORMANCE.md). The file is read once outside the timed loop; each iteration decodes the
// whole log.
#include <benchmark/benchmark.h>

#include <string>

#include "probecal/core/dataflash/autopilot.hpp"
#include "probecal/core/dataflash/reader.hpp"
#include "probecal/core/file_io.hpp"

namespace {

void ReadLog(benchmark::State& state, const char* name, bool extract) {
  const auto bytes =
      probecal::ReadFileBytes(std::string(PROBECAL_TEST_DATA_DIR) + "/flight/ardupilot/" + name);
  if (!bytes) {
    state.SkipWithError(bytes.error().ToString().c_str());
    return;
  }
  for (auto _ : state) {
    auto log = probecal::dataflash::ReadDataFlash(*bytes);
    if (!log) {
      state.SkipWithError(log.error().ToString().c_str());
      return;
    }
    if (extract) {
      auto series = probecal::dataflash::ExtractAutopilot(*log);
      benchmark::DoNotOptimize(series);
    }
    benchmark::DoNotOptimize(log);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(bytes->size()));
}

}  // namespace

BENCHMARK_CAPTURE(ReadLog, plane408_centre, "test_log_centre_position.BIN", false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ReadLog, plane423_center, "center_0003.bin", false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ReadLog, plane423_pilot, "pilot_0004.BIN", false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ReadLog, plane408_centre_extract, "test_log_centre_position.BIN", true)
    ->Unit(benchmark::kMillisecond);
