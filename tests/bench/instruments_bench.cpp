// Instrument file readers at flight scale: a 20-minute, 1 kHz probe DAQ CSV (1.2 M rows) must
// read at >= 100 MB/s; also the sonic CSV and the VN-300 binary stream. Throughput is reported
// as bytes per second (Google Benchmark's bytes_per_second counter).
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include "probecal/core/instruments/probe_daq.hpp"
#include "probecal/core/instruments/sonic.hpp"
#include "probecal/core/instruments/vn300.hpp"

namespace {

using namespace probecal;

const std::string& ProbeDaqFile() {
  static const std::string file = [] {
    flight::ProbeDaqSeries s;
    const std::size_t n = 1'200'000;  // 20 min at 1 kHz
    for (auto* v : {&s.time_s, &s.centre, &s.right, &s.left, &s.down, &s.up, &s.reference_pa}) {
      v->reserve(n);
    }
    for (std::size_t i = 0; i < n; ++i) {
      const double t = 0.001 * static_cast<double>(i);
      s.time_s.push_back(t);
      s.centre.push_back(600.0 + 25.0 * std::sin(0.7 * t));
      s.right.push_back(-40.0 * std::sin(1.3 * t));
      s.left.push_back(38.0 * std::sin(1.3 * t + 0.1));
      s.down.push_back(15.0 * std::cos(0.9 * t));
      s.up.push_back(-14.0 * std::cos(0.9 * t));
      s.reference_pa.push_back(95204.0 - 0.01 * t);
    }
    return instruments::WriteProbeDaqCsv(s, {"bench", "0", 1000.0});
  }();
  return file;
}

void BM_ReadProbeDaqCsv_20min_1kHz(benchmark::State& state) {
  const std::string& file = ProbeDaqFile();
  for (auto _ : state) {
    auto series = instruments::ReadProbeDaqCsv(file);
    if (!series || series->size() != 1'200'000) state.SkipWithError("read failed");
    benchmark::DoNotOptimize(series);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(file.size()));
  state.counters["file_MB"] = static_cast<double>(file.size()) / 1e6;
}
BENCHMARK(BM_ReadProbeDaqCsv_20min_1kHz)->Unit(benchmark::kMillisecond);

void BM_WriteProbeDaqCsv_20min_1kHz(benchmark::State& state) {
  auto series = instruments::ReadProbeDaqCsv(ProbeDaqFile());
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string out = instruments::WriteProbeDaqCsv(*series, {});
    bytes = out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes));
}
BENCHMARK(BM_WriteProbeDaqCsv_20min_1kHz)->Unit(benchmark::kMillisecond);

void BM_ReadSonicCsv_1h_20Hz(benchmark::State& state) {
  flight::SonicSeries s;
  for (int i = 0; i < 72'000; ++i) {
    s.time_unix_s.push_back(1780315200.0 + 0.05 * i);
    s.u.push_back(3.0 + std::sin(0.01 * i));
    s.v.push_back(-1.0 + std::cos(0.013 * i));
    s.w.push_back(0.1 * std::sin(0.1 * i));
    s.temperature_k.push_back(290.0 + 0.0001 * i);
  }
  const std::string file = instruments::WriteSonicCsv(s);
  for (auto _ : state) {
    auto series = instruments::ReadSonicCsv(file);
    if (!series) state.SkipWithError("read failed");
    benchmark::DoNotOptimize(series);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * file.size()));
}
BENCHMARK(BM_ReadSonicCsv_1h_20Hz)->Unit(benchmark::kMillisecond);

void BM_ReadVn300Stream_20min_200Hz(benchmark::State& state) {
  flight::InsSeries s;
  for (int i = 0; i < 240'000; ++i) {
    s.time_s.push_back(0.005 * i);
    s.gps_time_s.push_back(1.4e9 + 0.005 * i);
    for (auto* v : {&s.yaw_deg, &s.pitch_deg, &s.roll_deg, &s.p_rad_s, &s.q_rad_s, &s.r_rad_s,
                    &s.lat_deg, &s.lon_deg, &s.alt_m, &s.vn, &s.ve, &s.vd}) {
      v->push_back(std::sin(0.001 * i));
    }
    s.ins_status.push_back(6);
  }
  const std::string bytes = instruments::EncodeVn300Binary(s);
  for (auto _ : state) {
    auto r = instruments::ReadVn300Stream(bytes);
    if (!r) state.SkipWithError("read failed");
    benchmark::DoNotOptimize(r);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes.size()));
}
BENCHMARK(BM_ReadVn300Stream_20min_200Hz)->Unit(benchmark::kMillisecond);

}  // namespace
