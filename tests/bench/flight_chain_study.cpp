// The flight-chain study of issue 24 (a recorded study command, like the benchmarks): synthetic
// flights over many seeds with the effects real logs have, through the project's own alignment
// (and, with --correct, the bias correction), judged against the truth. Prints one CSV row per
// flight (--csv FILE) and a Markdown summary per group (scenario, reference lag, INS GPS time,
// noise, biases) on stdout: docs/flight-chain-study.md records its output.
//
//   probecal_flight_chain_study [--scenarios laminar-orbit,turbulent-orbit,...] [--seeds N]
//       [--first-seed K] [--lags 0,0.1,0.3,0.5] [--ins-gps on,off] [--noise on,off]
//       [--biases none,paper000,table1] [--correct [--method staged|joint|paper] [--spread N]
//       [--no-gate]] [--profile] [--true-probe-offset] [--duration S] [--threads N] [--csv FILE]
//       [--independent GENERATOR]   (flights from tests/independent instead of the simulator)
//       [--keep DIR]   (each flight's folder kept under DIR, for `probecal flight ...` on it)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "flight_study.hpp"

namespace {

using probecal::study::Biases;
using probecal::study::CaseResult;
using probecal::study::CaseSettings;
using probecal::study::Scenario;

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t comma = s.find(',', start);
    out.push_back(s.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

[[noreturn]] void Usage(const std::string& why) {
  std::fprintf(stderr, "flight_chain_study: %s\n", why.c_str());
  std::exit(2);
}

double Median(std::vector<double> v) {
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double Max(const std::vector<double>& v) {
  double m = std::nan("");
  for (double x : v) {
    if (std::isfinite(x) && !(m >= x)) m = x;
  }
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<Scenario> scenarios = {Scenario::kLaminarOrbit, Scenario::kTurbulentOrbit,
                                     Scenario::kSteppedTurbulent};
  std::vector<double> lags = {0.0, 0.1, 0.3, 0.5};
  std::vector<bool> gps = {true, false}, noise = {true};
  std::vector<Biases> biases = {Biases::kNone};
  int seeds = 10, first_seed = 1, threads = 2;
  bool correct = false, true_probe = false, gate = true, profile = false;
  std::string independent;
  probecal::bias::BiasMethod method = probecal::bias::BiasMethod::kStaged;
  int spread = 3;
  double duration = 0.0;
  std::string csv_path, keep;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) Usage(a + " needs a value");
      return argv[++i];
    };
    const auto onoff = [&](const std::string& list) {
      std::vector<bool> v;
      for (const auto& x : Split(list)) {
        if (x != "on" && x != "off") Usage(a + ": on or off");
        v.push_back(x == "on");
      }
      return v;
    };
    if (a == "--scenarios") {
      scenarios.clear();
      for (const auto& x : Split(value())) {
        auto s = probecal::study::ParseScenario(x);
        if (!s) Usage("unknown scenario " + x);
        scenarios.push_back(*s);
      }
    } else if (a == "--seeds") {
      seeds = std::atoi(value().c_str());
    } else if (a == "--first-seed") {
      first_seed = std::atoi(value().c_str());
    } else if (a == "--lags") {
      lags.clear();
      for (const auto& x : Split(value())) lags.push_back(std::atof(x.c_str()));
    } else if (a == "--ins-gps") {
      gps = onoff(value());
    } else if (a == "--noise") {
      noise = onoff(value());
    } else if (a == "--biases") {
      biases.clear();
      for (const auto& x : Split(value())) {
        if (x == "none") {
          biases.push_back(Biases::kNone);
        } else if (x == "paper000") {
          biases.push_back(Biases::kPaper000);
        } else if (x == "table1") {
          biases.push_back(Biases::kTableOne);
        } else {
          Usage("unknown biases " + x);
        }
      }
    } else if (a == "--correct") {
      correct = true;
    } else if (a == "--independent") {
      independent = value();
    } else if (a == "--profile") {
      profile = true;
    } else if (a == "--method") {
      const std::string m = value();
      auto parsed = probecal::bias::ParseBiasMethod(m);
      if (!parsed) Usage("--method: staged, joint or paper");
      method = *parsed;
    } else if (a == "--spread") {
      spread = std::atoi(value().c_str());
    } else if (a == "--no-gate") {
      gate = false;
    } else if (a == "--true-probe-offset") {
      true_probe = true;
    } else if (a == "--duration") {
      duration = std::atof(value().c_str());
    } else if (a == "--threads") {
      threads = std::max(1, std::atoi(value().c_str()));
    } else if (a == "--csv") {
      csv_path = value();
    } else if (a == "--keep") {
      keep = value();
    } else {
      Usage("unknown option " + a);
    }
  }
  if (seeds < 1) Usage("--seeds must be >= 1");
  std::vector<CaseSettings> cases;
  for (Scenario s : scenarios) {
    for (Biases b : biases) {
      for (bool n : noise) {
        for (bool g : gps) {
          for (double lag : lags) {
            for (int k = 0; k < seeds; ++k) {
              CaseSettings c;
              c.scenario = s;
              c.seed = static_cast<std::uint64_t>(first_seed + k);
              c.reference_lag_s = lag;
              c.ins_gps_time = g;
              c.noise = n;
              c.biases = b;
              c.duration_s = duration;
              c.correct = correct;
              c.profile = profile;
              c.independent_generator = independent;
              c.true_probe_offset = true_probe;
              c.keep_directory = keep;
              c.correction.method = method;
              c.correction.spread_parts = spread;
              c.correction.gate = gate;
              cases.push_back(c);
            }
          }
        }
      }
    }
  }
  std::vector<CaseResult> results(cases.size());
  std::mutex mutex;
  std::size_t next = 0, done = 0;
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&] {
      for (;;) {
        std::size_t i;
        {
          std::lock_guard lock(mutex);
          if (next >= cases.size()) return;
          i = next++;
        }
        results[i] = probecal::study::RunFlightCase(cases[i]);
        std::lock_guard lock(mutex);
        ++done;
        std::fprintf(stderr, "\rflight_chain_study: %zu/%zu", done, cases.size());
      }
    });
  }
  for (auto& t : pool) t.join();
  std::fprintf(stderr, "\n");
  static const char* kNames[] = {"dtheta", "dphi", "dgamma", "zeta", "dt"};
  if (!csv_path.empty()) {
    FILE* f = std::fopen(csv_path.c_str(), "w");
    if (f == nullptr) Usage("cannot write " + csv_path);
    std::fprintf(f,
                 "scenario,seed,lag_s,ins_gps,noise,biases,ok,probe_err_ms,probe_max_ms,"
                 "probe_sigma_ms,tau_s,tau_sigma_s,ins_err_ms,ins_sigma_ms,utc_err_ms,"
                 "utc_sigma_ms,rmse_e,rmse_n,rmse_u,warnings,arsp_err_ms,arsp_sigma_ms,arsp_used,"
                 "triangle_err_ms,triangle_sigma_ms,triangle_used,ins_max_ms");
    if (correct) {
      std::fprintf(f, ",change_rms,corr_rmse_e,corr_rmse_n,corr_rmse_u,correction_s");
      for (const char* n : kNames) {
        std::fprintf(f, ",%s,%s_u,%s_true,%s_applied,%s_z", n, n, n, n, n);
      }
    }
    if (profile) {
      std::fprintf(f, ",levels,tke_err,stress_err,tke_err_corrected,stress_err_corrected");
    }
    std::fprintf(f, ",error\n");
    for (const CaseResult& r : results) {
      const CaseSettings& c = r.settings;
      std::fprintf(
          f,
          "%s,%llu,%g,%d,%d,%s,%d,%.4f,%.4f,%.4f,%.5f,%.5f,%.4f,%.4f,%.4f,%.4f,%.5f,%.5f,%.5f,%zu",
          std::string(ToString(c.scenario)).c_str(), static_cast<unsigned long long>(c.seed),
          c.reference_lag_s, c.ins_gps_time ? 1 : 0, c.noise ? 1 : 0,
          std::string(ToString(c.biases)).c_str(), r.ok ? 1 : 0, 1e3 * r.probe.error_s,
          1e3 * r.probe.max_error_s, 1e3 * r.probe.uncertainty_s, r.reference_tau_s,
          r.reference_tau_sigma_s, 1e3 * r.ins.error_s, 1e3 * r.ins.uncertainty_s,
          1e3 * r.utc.error_s, 1e3 * r.utc.uncertainty_s, r.wind_rmse[0], r.wind_rmse[1],
          r.wind_rmse[2], r.warnings.size());
      for (int k = 0; k < 2; ++k) {
        std::fprintf(f, ",%.4f,%.4f,%d", 1e3 * r.probe_estimates[k].error_s,
                     1e3 * r.probe_estimates[k].uncertainty_s, r.probe_estimate_used[k] ? 1 : 0);
      }
      std::fprintf(f, ",%.4f", 1e3 * r.ins.max_error_s);
      if (correct) {
        std::fprintf(f, ",%.5f,%.5f,%.5f,%.5f,%.3f", r.correction_change_rms, r.corrected_rmse[0],
                     r.corrected_rmse[1], r.corrected_rmse[2], r.correction_s);
        for (int k = 0; k < probecal::bias::kParameters; ++k) {
          std::fprintf(f, ",%.6g,%.6g,%.6g,%d,%.4g", r.estimate[k], r.uncertainty[k], r.truth[k],
                       r.applied[k] ? 1 : 0, r.significance[k]);
        }
      }
      if (profile) {
        std::fprintf(f, ",%d,%.4f,%.4f,%.4f,%.4f", r.levels, r.worst_tke_error,
                     r.worst_stress_error, r.worst_tke_error_corrected,
                     r.worst_stress_error_corrected);
      }
      std::string e = r.error;
      std::replace(e.begin(), e.end(), ',', ';');
      std::replace(e.begin(), e.end(), '\n', ' ');
      std::fprintf(f, ",%s\n", e.c_str());
    }
    std::fclose(f);
  }
  // Summary per group.
  using Key = std::tuple<std::string, std::string, double, bool, bool>;
  std::map<Key, std::vector<const CaseResult*>> groups;
  for (const CaseResult& r : results) {
    const CaseSettings& c = r.settings;
    groups[{std::string(ToString(c.scenario)), std::string(ToString(c.biases)), c.reference_lag_s,
            c.ins_gps_time, c.noise}]
        .push_back(&r);
  }
  std::printf(
      "| scenario | biases | lag s | INS GPS time | noise | ok | probe |err| at the centre median "
      "/ "
      "max ms | probe |err| over the flight median / max ms | probe <= 5 ms | probe in 2 sigma | "
      "tau median s | INS |err| max ms | INS in 2 sigma | "
      "UTC |err| max ms | wind RMSE median / max m/s |%s%s\n",
      correct ? " change RMS median / max m/s | change <= 0.01 | applied within 2 sigma of truth "
                "| corrected RMSE median / max m/s |"
              : "",
      profile ? " k err max % | stress err max % |" : "");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|%s%s\n",
              correct ? "---|---|---|---|" : "", profile ? "---|---|" : "");
  for (const auto& [key, rs] : groups) {
    std::vector<double> pc, pe, ie, ue, rmse, tau, change, corr, tke, stress, tke_c, stress_c;
    int ok = 0, within5 = 0, pcover = 0, icover = 0, small_change = 0, covered = 0;
    for (const CaseResult* r : rs) {
      if (!r->ok) continue;
      ++ok;
      pc.push_back(std::abs(r->probe.error_s) * 1e3);
      pe.push_back(std::abs(r->probe.max_error_s) * 1e3);
      ie.push_back(std::abs(r->ins.max_error_s) * 1e3);
      ue.push_back(std::abs(r->utc.error_s) * 1e3);
      tau.push_back(r->reference_tau_s);
      within5 += std::abs(r->probe.max_error_s) <= 0.005;
      pcover += std::abs(r->probe.error_s) <= 2.0 * r->probe.uncertainty_s;
      icover += std::abs(r->ins.error_s) <= 2.0 * r->ins.uncertainty_s;
      rmse.push_back(std::max({r->wind_rmse[0], r->wind_rmse[1], r->wind_rmse[2]}));
      change.push_back(r->correction_change_rms);
      small_change += r->correction_change_rms <= 0.01;
      bool all_covered = true;
      for (int k = 0; k < probecal::bias::kParameters; ++k) {
        if (!r->applied[k]) continue;
        all_covered =
            all_covered && std::abs(r->estimate[k] - r->truth[k]) <= 2.0 * r->uncertainty[k];
      }
      covered += all_covered;
      corr.push_back(std::max({r->corrected_rmse[0], r->corrected_rmse[1], r->corrected_rmse[2]}));
      tke.push_back(100.0 * r->worst_tke_error);
      stress.push_back(100.0 * r->worst_stress_error);
      tke_c.push_back(100.0 * r->worst_tke_error_corrected);
      stress_c.push_back(100.0 * r->worst_stress_error_corrected);
    }
    const auto& [scenario, b, lag, g, n] = key;
    std::printf(
        "| %s | %s | %.2f | %s | %s | %d/%zu | %.1f / %.1f | %.1f / %.1f | %d/%d | %d/%d | %.3f | "
        "%.2f | "
        "%d/%d | %.2f | %.4f / %.4f |",
        scenario.c_str(), b.c_str(), lag, g ? "yes" : "no", n ? "yes" : "no", ok, rs.size(),
        Median(pc), Max(pc), Median(pe), Max(pe), within5, ok, pcover, ok, Median(tau), Max(ie),
        icover, ok, Max(ue), Median(rmse), Max(rmse));
    if (correct) {
      std::printf(" %.4f / %.4f | %d/%d | %d/%d | %.4f / %.4f |", Median(change), Max(change),
                  small_change, ok, covered, ok, Median(corr), Max(corr));
    }
    if (profile) {
      if (correct) {
        std::printf(" %.1f (corrected %.1f) | %.1f (corrected %.1f) |", Max(tke), Max(tke_c),
                    Max(stress), Max(stress_c));
      } else {
        std::printf(" %.1f | %.1f |", Max(tke), Max(stress));
      }
    }
    std::printf("\n");
  }
  for (const CaseResult& r : results) {
    if (!r.ok) {
      std::printf("\nfailed: %s seed %llu lag %g: %s",
                  std::string(ToString(r.settings.scenario)).c_str(),
                  static_cast<unsigned long long>(r.settings.seed), r.settings.reference_lag_s,
                  r.error.c_str());
    }
  }
  std::printf("\n");
  return 0;
}
