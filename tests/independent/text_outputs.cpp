// SPDX-License-Identifier: GPL-3.0-or-later
// probe_daq.csv (probecal.probe-daq v1), imet.txt (iMet-XQ2 raw serial lines) and flight.json
// (probecal.flight v1).
#include <cmath>
#include <cstdio>

#include "flight.hpp"

namespace indep {

std::string WriteProbeDaq(const Flight& f) {
  const bool noise = f.opt.noise;
  Rng rng(f.opt.seed, 300);
  const double n = noise ? 1.0 : 0.0;
  const double rate = 1.0 + f.clk.daq_drift_ppm * 1e-6;
  const double abs_offset = n * rng.Uniform(-8.0, 8.0);  // absolute reference sensor offset, Pa
  std::string out =
      "# probecal.probe-daq v1\n# device: independent generator DAQ (5 x differential, 1 x absolute)\n"
      "# serial: IND-" + std::to_string(f.opt.seed) + "\n# sample_rate_hz: 1000\n# units: Pa\n"
      "time_s,p1_pa,p2_pa,p3_pa,p4_pa,p5_pa,p_ref_abs_pa\n";
  out.reserve(static_cast<size_t>(f.Duration() * 1000 * 75));
  const int64_t c0_us = static_cast<int64_t>(std::llround(f.clk.daq * 1e6));
  double lag[5];
  bool first = true;
  char buf[256];
  for (int64_t c = (c0_us + 999) / 1000 * 1000;; c += 1000) {
    double t = static_cast<double>(c - c0_us) * 1e-6 / rate;  // true time of the sample
    if (t > f.Duration()) break;
    Sample s = f.hist.At(t - f.bias.dt_s);  // stamped t holds the flow of t - dt
    double p[5];
    for (int i = 0; i < 5; ++i) {
      double hole_abs = s.ps_tip + s.dp[i] / f.bias.zeta;
      if (first) lag[i] = hole_abs;
      lag[i] = LagStep(lag[i], hole_abs, 1e-3, f.opt.tubing_lag);
      p[i] = lag[i] - s.p_ref + 0.5 * n * rng.Gauss();
    }
    first = false;
    double pref = s.p_ref + abs_offset + 1.5 * n * rng.Gauss();
    std::snprintf(buf, sizeof buf, "%.6f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f\n", static_cast<double>(c) * 1e-6, p[0], p[1],
                  p[2], p[3], p[4], pref);
    out += buf;
  }
  return out;
}

std::string WriteImet(const Flight& f) {
  const Scenario& sc = f.sc;
  Rng rng(f.opt.seed, 400);
  const double n = f.opt.noise ? 1.0 : 0.0;
  const double phase = rng.Uniform(0.05, 0.95);  // where in its UTC second the sonde samples
  const double start = f.StartUnix();
  std::string out;
  char buf[256];
  for (int64_t sec = static_cast<int64_t>(std::floor(start));; ++sec) {
    double t = static_cast<double>(sec) + phase - start;
    if (t < 0) continue;
    if (t > f.Duration()) break;
    Sample s = f.hist.At(t);
    double lat, lon;
    sc.geo.ToLatLon(s.pn + 1.5 * n * rng.Gauss(), s.pe + 1.5 * n * rng.Gauss(), &lat, &lon);
    double alt = sc.geo.ground_msl - s.pd + 3.0 * n * rng.Gauss();
    Civil c = CivilFromUnix(sec);
    std::snprintf(buf, sizeof buf, "XQ,%+07ld,%+05ld,%+05ld,%+05ld,%04d/%02u/%02u,%02u:%02u:%02u,%+011lld,%+011lld,%+09lld,%02d\r\n",
                  std::lround(s.imet_p + 2.0 * n * rng.Gauss()),
                  std::lround((s.imet_t - 273.15 + 0.03 * n * rng.Gauss()) * 100.0),
                  std::lround((s.imet_rh + 0.3 * n * rng.Gauss()) * 10.0),
                  std::lround((s.imet_th - 273.15 + 0.4) * 100.0), c.year, c.month, c.day, c.hour, c.minute, c.second,
                  static_cast<long long>(std::llround(lon * 1e7)), static_cast<long long>(std::llround(lat * 1e7)),
                  static_cast<long long>(std::llround(alt * 1000.0)), 9 + static_cast<int>(sec % 3));
    out += buf;
  }
  return out;
}

std::string WriteFlightJson(const Flight& f) {
  char buf[2048];
  std::snprintf(buf, sizeof buf,
                "{\n  \"schema\": \"probecal.flight\", \"schema_version\": 1,\n"
                "  \"flight_id\": \"independent-%s-seed%llu\", \"platform_name\": \"IND01\",\n"
                "  \"calibration\": {\"file\": \"calibration.json\"},\n"
                "  \"streams\": {\n"
                "    \"probe_daq\": {\"file\": \"probe_daq.csv\", \"units\": \"Pa\"},\n"
                "    \"ins\":       {\"file\": \"ins.vn300\", \"format\": \"vn300\"},\n"
                "    \"autopilot\": {\"file\": \"autopilot.bin\", \"format\": \"dataflash\"},\n"
                "    \"ptu\":       {\"file\": \"imet.txt\", \"format\": \"imet-xq\"}\n"
                "  },\n"
                "  \"time_reference\": \"autopilot\",\n"
                "  \"lever_arm_m\": [%s, %s, %s],\n"
                "  \"probe_mounting_deg\": {\"roll\": 0, \"pitch\": 0, \"yaw\": 0},\n"
                "  \"output_rate_hz\": 200,\n"
                "  \"truth\": \"truth.csv\"\n}\n",
                f.opt.scenario_name.c_str(), static_cast<unsigned long long>(f.opt.seed),
                Shortest(kProbeLever.x()).c_str(), Shortest(kProbeLever.y()).c_str(), Shortest(kProbeLever.z()).c_str());
  return buf;
}

}  // namespace indep
