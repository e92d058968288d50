// The flight chain on synthetic flights with the effects real logs have (issue 24): scenario
// presets drawn per seed (wind direction, airspeed-change times, clock drifts), the autopilot
// airspeed as ArduPilot 4.x logs it with an optional first-order lag, GPS records stamped after
// their fix, VN-300 packets with or without GPS time, sensor noise or none. RunFlightCase writes
// the flight in its real formats, reads it back, aligns it with the project's own alignment, and
// judges the wind, every clock offset and (optionally) the bias correction against the truth.
// The ctest suites run a few seeds; tests/bench/flight_chain_study.cpp runs many and writes
// the table of docs/flight-chain-study.md.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "probecal/core/bias/bias_correction.hpp"
#include "probecal/core/sim/options.hpp"

namespace probecal::study {

enum class Scenario { kLaminarOrbit, kTurbulentOrbit, kSteppedTurbulent, kRacetrack };
std::string_view ToString(Scenario s);  // "laminar-orbit", ...
std::optional<Scenario> ParseScenario(std::string_view text);

enum class Biases { kNone, kPaper000, kTableOne };
std::string_view ToString(Biases b);

struct CaseSettings {
  Scenario scenario = Scenario::kLaminarOrbit;
  std::uint64_t seed = 1;
  double reference_lag_s = 0.0;  // first-order lag of the autopilot airspeed
  bool ins_gps_time = true;
  bool noise = true;
  Biases biases = Biases::kNone;
  double duration_s = 0.0;  // 0: the scenario's own
  // The probe's clock tied by its true offset (as the bias tests do: the injected dt stays for
  // the correction to find) instead of the alignment.
  bool true_probe_offset = false;
  // Not empty: the flight comes from this independent generator (tests/independent, run as a
  // program with the case's scenario, seed, lag, biases, INS GPS time and noise) instead of the
  // project's simulator.
  std::string independent_generator;
  // Not empty: the flight's folder is written under this directory (named after the case) and
  // kept, to look into one case with `probecal flight process/correct`.
  std::string keep_directory;
  bool profile = false;  // loiter-level statistics against the truth (uncorrected and corrected)
  bool correct = false;  // run flight correct (staged) too
  bias::BiasCorrectionOptions correction = DefaultCorrection();
  static bias::BiasCorrectionOptions DefaultCorrection() {
    bias::BiasCorrectionOptions o;
    o.spread_parts = 3;  // as `flight correct` runs by default
    return o;
  }
};

// The simulation options of a case (realistic defaults of issue 24, drawn from the seed).
sim::FlightSimulationOptions MakeOptions(const CaseSettings& c);

struct OffsetResult {
  double error_s = std::numeric_limits<double>::quiet_NaN();      // at the estimate's centre
  double max_error_s = std::numeric_limits<double>::quiet_NaN();  // over the output span
  double uncertainty_s = std::numeric_limits<double>::quiet_NaN();
};

struct CaseResult {
  CaseSettings settings;
  bool ok = false;
  std::string error;
  OffsetResult probe, ins, utc;
  // The probe's independent estimates (autopilot airspeed, wind triangle): error and sigma at
  // the offset's centre (NaN when absent), and whether each was used.
  std::array<OffsetResult, 2> probe_estimates;
  std::array<bool, 2> probe_estimate_used{};
  double reference_tau_s = std::numeric_limits<double>::quiet_NaN();
  double reference_tau_sigma_s = std::numeric_limits<double>::quiet_NaN();
  std::array<double, 3> wind_rmse{};  // east, north, up after flight process
  std::vector<std::string> warnings;
  // With profile: over the loiter levels, the worst |k - k_true| / k_true and the worst stress
  // error over the largest true stress, of the wind as processed and as corrected.
  int levels = 0;
  double worst_tke_error = 0.0, worst_stress_error = 0.0;
  double worst_tke_error_corrected = 0.0, worst_stress_error_corrected = 0.0;
  // With correct:
  std::array<double, 3> corrected_rmse{};
  double correction_change_rms = 0.0;  // RMS of corrected - uncorrected wind (all components)
  std::array<double, bias::kParameters> estimate{}, uncertainty{}, truth{};
  std::array<bool, bias::kParameters> applied{};
  std::array<std::string, bias::kParameters> reasons;    // why not applied
  std::array<double, bias::kParameters> significance{};  // of the first estimate (all free)
  std::vector<std::string> correction_warnings;
  double correction_s = 0.0;
};

CaseResult RunFlightCase(const CaseSettings& settings);

}  // namespace probecal::study
