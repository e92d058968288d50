// Wind product files: write and read a 240 k-row series (40 min at 100 Hz) as NetCDF (deflate
// levels 0, 1, 4; lossless and quantized to 7 significant digits) and CSV. Bytes per second count
// the raw in-memory data (19 doubles and one 32-bit flag word per row = 156 bytes); the counter
// file_MB is the size on disk.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "../core/output/wind_test_series.hpp"
#include "probecal/core/output/wind_csv.hpp"
#include "probecal/core/output/wind_netcdf.hpp"

namespace {

namespace fs = std::filesystem;
using probecal::output::testing::ScratchDir;
using probecal::output::testing::SyntheticProvenance;
using probecal::output::testing::SyntheticWindSeries;

constexpr std::int64_t kRawBytesPerRow = 19 * 8 + 4;

const probecal::flight::WindSeries& Series(std::size_t rows) {
  static const auto series = SyntheticWindSeries(rows, 3);
  return series;
}

void BM_WriteWindNetcdf(benchmark::State& state) {
  const auto& series = Series(240'000);
  const ScratchDir dir;
  const fs::path file = dir.path() / "wind.nc";
  probecal::output::NetcdfWriteOptions options;
  options.deflate_level = static_cast<int>(state.range(0));
  options.significant_digits = static_cast<int>(state.range(1));
  options.date_created = "2024-01-01T00:00:00Z";
  for (auto _ : state) {
    if (!probecal::output::WriteWindNetcdf(file, series, SyntheticProvenance(), options)) {
      state.SkipWithError("write failed");
      return;
    }
  }
  state.SetBytesProcessed(state.iterations() * kRawBytesPerRow *
                          static_cast<std::int64_t>(series.size()));
  state.counters["file_MB"] = static_cast<double>(fs::file_size(file)) / 1e6;
}
// Args: deflate level, significant digits (0 = lossless).
BENCHMARK(BM_WriteWindNetcdf)
    ->ArgNames({"deflate", "digits"})
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({4, 0})
    ->Args({4, 7})
    ->Unit(benchmark::kMillisecond);

void BM_ReadWindNetcdf(benchmark::State& state) {
  const auto& series = Series(240'000);
  const ScratchDir dir;
  const fs::path file = dir.path() / "wind.nc";
  if (!probecal::output::WriteWindNetcdf(file, series, SyntheticProvenance())) {
    state.SkipWithError("write failed");
    return;
  }
  for (auto _ : state) {
    auto back = probecal::output::ReadWindNetcdf(file);
    if (!back) {
      state.SkipWithError("read failed");
      return;
    }
    benchmark::DoNotOptimize(back->eastward.data());
  }
  state.SetBytesProcessed(state.iterations() * kRawBytesPerRow *
                          static_cast<std::int64_t>(series.size()));
}
BENCHMARK(BM_ReadWindNetcdf)->Unit(benchmark::kMillisecond);

void BM_WriteWindCsv(benchmark::State& state) {
  const auto& series = Series(240'000);
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string csv = probecal::output::WriteWindCsv(series, SyntheticProvenance());
    bytes = csv.size();
    benchmark::DoNotOptimize(csv.data());
  }
  state.SetBytesProcessed(state.iterations() * kRawBytesPerRow *
                          static_cast<std::int64_t>(series.size()));
  state.counters["file_MB"] = static_cast<double>(bytes) / 1e6;
}
BENCHMARK(BM_WriteWindCsv)->Unit(benchmark::kMillisecond);

void BM_ReadWindCsv(benchmark::State& state) {
  const auto& series = Series(240'000);
  const std::string csv = probecal::output::WriteWindCsv(series, SyntheticProvenance());
  for (auto _ : state) {
    auto back = probecal::output::ReadWindCsv(csv);
    if (!back) {
      state.SkipWithError("read failed");
      return;
    }
    benchmark::DoNotOptimize(back->eastward.data());
  }
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(csv.size()));
}
BENCHMARK(BM_ReadWindCsv)->Unit(benchmark::kMillisecond);

}  // namespace
