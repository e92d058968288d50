// SPDX-License-Identifier: GPL-3.0-or-later
// probecal_independent_flight: a synthetic UAS flight with a five-hole probe, written in the real
// file formats, designed without reference to probecal's own simulator. See README.md.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>

#include "flight.hpp"

namespace {

using indep::Options;
using indep::ScenarioKind;

const char* kUsage =
    "usage: probecal_independent_flight -o DIR [--scenario orbit-laminar|orbit-turbulent|stepped-turbulent|"
    "racetrack-laminar]\n"
    "         [--seed N] [--duration S] [--reference-lag S] [--biases none|paper000|table1]\n"
    "         [--ins-gps-time on|off] [--noise on|off] [--gps-latency-max S] [--daq-drift-ppm X]\n"
    "         [--tubing-lag S]\n";

[[noreturn]] void Bad(const std::string& msg) {
  std::cerr << "probecal_independent_flight: " << msg << "\n" << kUsage;
  std::exit(2);
}

double Number(const std::string& opt, const std::string& v, double lo, double hi) {
  char* end = nullptr;
  double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !std::isfinite(x)) Bad(opt + ": '" + v + "' is not a number");
  if (x < lo || x > hi) Bad(opt + ": " + v + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return x;
}
bool OnOff(const std::string& opt, const std::string& v) {
  if (v == "on") return true;
  if (v == "off") return false;
  Bad(opt + " must be on or off, not '" + v + "'");
}

Options Parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      std::cout << kUsage;
      std::exit(0);
    }
    if (i + 1 >= argc) Bad(a + " needs a value (or is unknown)");
    std::string v = argv[++i];
    if (a == "-o" || a == "--output") {
      o.out_dir = v;
    } else if (a == "--scenario") {
      o.scenario_name = v;
      if (v == "orbit-laminar") o.kind = ScenarioKind::kOrbitLaminar;
      else if (v == "orbit-turbulent") o.kind = ScenarioKind::kOrbitTurbulent;
      else if (v == "stepped-turbulent") o.kind = ScenarioKind::kSteppedTurbulent;
      else if (v == "racetrack-laminar") o.kind = ScenarioKind::kRacetrackLaminar;
      else Bad("unknown scenario '" + v + "'");
    } else if (a == "--seed") {
      o.seed = static_cast<uint64_t>(Number(a, v, 0, 9.0e15));
      if (static_cast<double>(o.seed) != std::stod(v)) Bad("--seed must be a whole number");
    } else if (a == "--duration") {
      o.duration = Number(a, v, 30.0, 3600.0);
    } else if (a == "--reference-lag") {
      o.reference_lag = Number(a, v, 0.0, 5.0);
    } else if (a == "--biases") {
      if (v != "none" && v != "paper000" && v != "table1") Bad("--biases must be none, paper000 or table1, not '" + v + "'");
      o.biases = v;
    } else if (a == "--ins-gps-time") {
      o.ins_gps_time = OnOff(a, v);
    } else if (a == "--noise") {
      o.noise = OnOff(a, v);
    } else if (a == "--gps-latency-max") {
      o.gps_latency_max = Number(a, v, 0.0, 0.5);
    } else if (a == "--daq-drift-ppm") {
      o.daq_drift_ppm = Number(a, v, -1000.0, 1000.0);
    } else if (a == "--tubing-lag") {
      o.tubing_lag = Number(a, v, 0.0, 0.5);
    } else {
      Bad("unknown option '" + a + "'");
    }
  }
  if (o.out_dir.empty()) Bad("-o DIR is required");
  return o;
}

void Save(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream f(p, std::ios::binary);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!f) throw std::runtime_error("cannot write " + p.string());
}

}  // namespace

int main(int argc, char** argv) {
  using namespace indep;
  Options opt = Parse(argc, argv);
  try {
    Flight f;
    f.opt = opt;
    f.sc = MakeScenario(opt);
    f.bias = BiasesByName(opt.biases);
    Rng rng(opt.seed, 2);
    f.clk.autopilot = std::round((96.0 + rng.Uniform(0.0, 30.0)) * 1e6) / 1e6;
    f.clk.ins = std::round((30.0 + rng.Uniform(0.0, 250.0)) * 1e9) / 1e9;
    f.clk.daq = std::round((2.0 + rng.Uniform(0.0, 15.0)) * 1e6) / 1e6;
    f.clk.daq_drift_ppm = opt.daq_drift_ppm;
    double margin = std::abs(f.bias.dt_s) + 1.0;
    f.hist = Simulate(f.sc, f.probe, -margin, f.sc.duration + margin);

    std::filesystem::path dir(opt.out_dir);
    std::filesystem::create_directories(dir);
    std::string ins, truth;
    WriteInsAndTruth(f, &ins, &truth);
    Save(dir / "ins.vn300", ins);
    Save(dir / "truth.csv", truth);
    Save(dir / "autopilot.bin", WriteAutopilotLog(f));
    Save(dir / "probe_daq.csv", WriteProbeDaq(f));
    Save(dir / "imet.txt", WriteImet(f));
    int64_t start_s = f.sc.start_unix_ns / 1000000000LL;
    int64_t cal_day = start_s - static_cast<int64_t>(rng.Uniform(10.0, 60.0)) * 86400;
    Save(dir / "probe.pcf", f.probe.WritePcf(opt.seed, cal_day, opt.noise));
    Save(dir / "flight.json", WriteFlightJson(f));

    Civil c = CivilFromUnix(start_s);
    Vec3 w = f.sc.wind.At(f.sc.level_heights.front());
    std::printf("independent flight: %s seed %llu, %.0f s from %04d-%02u-%02uT%02u:%02u:%02u.%03lldZ, wind %.2f m/s from "
                "%.0f deg at %.0f m, turbulence %s, biases %s, reference lag %.3g s, noise %s -> %s\n",
                opt.scenario_name.c_str(), static_cast<unsigned long long>(opt.seed), f.sc.duration, c.year, c.month,
                c.day, c.hour, c.minute, c.second,
                static_cast<long long>(f.sc.start_unix_ns / 1000000LL % 1000), w.head<2>().norm(),
                Wrap360(std::atan2(-w.y(), -w.x()) / kDeg), f.sc.level_heights.front(),
                f.sc.turb.enabled ? "on" : "off", opt.biases.c_str(), opt.reference_lag, opt.noise ? "on" : "off",
                dir.string().c_str());
  } catch (const std::exception& e) {
    std::cerr << "probecal_independent_flight: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
