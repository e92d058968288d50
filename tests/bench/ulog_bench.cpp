// Parse speed of the PX4 ULog reader on the real logs of tests/data/flight/px4 (bytes already in
// memory; the MB/s counter is input bytes per second), and of the autopilot extraction.
#include <benchmark/benchmark.h>

#include <string>

#include "probecal/core/file_io.hpp"
#include "probecal/core/ulog/ulog_autopilot.hpp"
#include "probecal/core/ulog/ulog_reader.hpp"

namespace {

std::string Fixture(const char* name) {
  auto bytes = probecal::ReadFileBytes(std::string(PROBECAL_TEST_DATA_DIR) + "/flight/px4/" + name);
  return bytes ? *bytes : std::string{};
}

void ReadULogFile(benchmark::State& state, const char* name,
                  const probecal::ulog::ULogReadOptions& options) {
  const std::string bytes = Fixture(name);
  if (bytes.empty()) {
    state.SkipWithError("fixture missing");
    return;
  }
  for (auto _ : state) {
    auto log = probecal::ulog::ReadULog(bytes, options);
    if (!log) {
      state.SkipWithError(log.error().ToString().c_str());
      return;
    }
    benchmark::DoNotOptimize(log->messages.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(bytes.size()));
}

void BM_ReadULog_Sample(benchmark::State& state) { ReadULogFile(state, "sample.ulg", {}); }
void BM_ReadULog_SampleLogSmall(benchmark::State& state) {
  ReadULogFile(state, "sample_log_small.ulg", {});
}
void BM_ReadULog_Tagged(benchmark::State& state) {
  ReadULogFile(state, "sample_logging_tagged_and_default_params.ulg", {});
}
// Only the topics ExtractAutopilotFromUlog reads: the other data messages are framed, checked
// and skipped.
void BM_ReadULog_SampleAutopilotTopicsOnly(benchmark::State& state) {
  probecal::ulog::ULogReadOptions options;
  options.topics = {"vehicle_attitude", "vehicle_gps_position", "sensor_gps",
                    "airspeed",         "airspeed_validated",   "differential_pressure",
                    "vehicle_air_data", "sensor_combined"};
  ReadULogFile(state, "sample.ulg", options);
}

void BM_ExtractAutopilot_SampleLogSmall(benchmark::State& state) {
  const auto log = probecal::ulog::ReadULog(Fixture("sample_log_small.ulg"));
  if (!log) {
    state.SkipWithError("read failed");
    return;
  }
  for (auto _ : state) {
    auto series = probecal::ulog::ExtractAutopilotFromUlog(*log);
    benchmark::DoNotOptimize(series);
  }
}

}  // namespace

BENCHMARK(BM_ReadULog_Sample)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadULog_SampleLogSmall)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadULog_Tagged)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadULog_SampleAutopilotTopicsOnly)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExtractAutopilot_SampleLogSmall)->Unit(benchmark::kMicrosecond);
