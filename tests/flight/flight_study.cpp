// Scenario presets and one case of the flight-chain study (flight_study.hpp).
#include "flight_study.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "probecal/calibration/calibration_points.hpp"
#include "probecal/calibration/fit.hpp"
#include "probecal/calibration/pcf_reader.hpp"
#include "probecal/calibration/synthetic_flight_files.hpp"
#include "probecal/core/file_io.hpp"
#include "probecal/core/flight/flight_process.hpp"
#include "probecal/core/flight/truth_check.hpp"
#include "probecal/core/profile/level_statistics.hpp"
#include "probecal/core/profile/levels.hpp"
#include "probecal/core/signal/resample.hpp"
#include "probecal/core/sim/synthetic_flight.hpp"

namespace probecal::study {
namespace {

// A uniform draw in [lo, hi) from the seed and a purpose (independent of the flight's own
// random streams).
double Draw(std::uint64_t seed, std::uint64_t purpose, double lo, double hi) {
  std::uint64_t x = seed * 0x9E3779B97F4A7C15ULL + purpose * 0xBF58476D1CE4E5B9ULL + 1;
  x ^= x >> 30;
  x *= 0xBF58476D1CE4E5B9ULL;
  x ^= x >> 27;
  x *= 0x94D049BB133111EBULL;
  x ^= x >> 31;
  return lo + (hi - lo) * static_cast<double>(x >> 11) * 0x1.0p-53;
}

sim::TurbulenceOptions Turbulence() {
  sim::TurbulenceOptions t;
  t.enabled = true;
  t.sigma_u_mps = t.sigma_v_mps = t.sigma_w_mps = 0.5;
  t.uw_covariance_m2_s2 = -0.05;
  t.integral_length_m = 100.0;
  return t;
}

std::atomic<int> g_case_counter{0};

// The worst relative TKE error and stress error (over the largest true stress) of the loiter
// levels of `wind` against the truth over the same samples.
void ProfileErrors(const flight::WindSeries& wind, const flight::AlignedFlight& aligned,
                   const sim::FlightTruth& truth, int& levels, double& tke, double& stress) {
  levels = 0;
  tke = stress = 0.0;
  auto found = profile::FindLevels(aligned.time_s, aligned.alt_m);
  if (!found) return;
  signal::ResampleOptions ro;
  ro.max_gap_s = 1.0;
  auto te = signal::ResampleCubic(truth.time_unix_s, truth.wind_east, wind.time_unix_s, ro);
  auto tn = signal::ResampleCubic(truth.time_unix_s, truth.wind_north, wind.time_unix_s, ro);
  auto tu = signal::ResampleCubic(truth.time_unix_s, truth.wind_up, wind.time_unix_s, ro);
  if (!te || !tn || !tu) return;
  for (const profile::Level& l : *found) {
    if (l.kind != profile::LevelKind::kLoiter) continue;
    auto s = profile::ComputeLevelStatistics(wind, l, aligned.output_rate_hz);
    const std::size_t b = l.begin, m = l.end - l.begin;
    auto t = profile::ComputeReynoldsStress(
        std::span(*te).subspan(b, m), std::span(*tn).subspan(b, m), std::span(*tu).subspan(b, m));
    if (!s || !t) continue;
    ++levels;
    const auto& r = s->stress;
    tke = std::max(tke, std::abs(r.Tke() - t->Tke()) / t->Tke());
    const double largest = t->Largest();
    for (const auto& [a, x] :
         {std::pair{r.u1u1, t->u1u1}, std::pair{r.u2u2, t->u2u2}, std::pair{r.u3u3, t->u3u3},
          std::pair{r.u1u2, t->u1u2}, std::pair{r.u1u3, t->u1u3}, std::pair{r.u2u3, t->u2u3}}) {
      stress = std::max(stress, std::abs(a - x) / largest);
    }
  }
}

}  // namespace

std::string_view ToString(Scenario s) {
  switch (s) {
    case Scenario::kLaminarOrbit:
      return "laminar-orbit";
    case Scenario::kTurbulentOrbit:
      return "turbulent-orbit";
    case Scenario::kSteppedTurbulent:
      return "stepped-turbulent";
    case Scenario::kRacetrack:
      return "racetrack";
  }
  return "";
}

std::optional<Scenario> ParseScenario(std::string_view text) {
  for (Scenario s : {Scenario::kLaminarOrbit, Scenario::kTurbulentOrbit,
                     Scenario::kSteppedTurbulent, Scenario::kRacetrack}) {
    if (text == ToString(s)) return s;
  }
  return std::nullopt;
}

std::string_view ToString(Biases b) {
  return b == Biases::kNone ? "none" : b == Biases::kPaper000 ? "paper000" : "table1";
}

sim::FlightSimulationOptions MakeOptions(const CaseSettings& c) {
  sim::FlightSimulationOptions o;
  const std::uint64_t s = c.seed;
  o.seed = s;
  o.flight_id = std::string(ToString(c.scenario)) + "-" + std::to_string(s);
  o.duration_s = 300.0;
  o.trajectory.kind = sim::TrajectoryKind::kOrbit;
  o.trajectory.altitude_agl_m = 50.0;
  o.trajectory.start_bearing_deg = Draw(s, 1, 0.0, 360.0);
  o.trajectory.turn = Draw(s, 2, 0.0, 1.0) < 0.5 ? sim::TurnDirection::kClockwise
                                                 : sim::TurnDirection::kCounterClockwise;
  o.trajectory.airspeed_changes = {{60.0 + Draw(s, 3, -10, 10), 20.0 + Draw(s, 4, -0.5, 0.5)},
                                   {160.0 + Draw(s, 5, -10, 10), 17.0 + Draw(s, 6, -0.5, 0.5)},
                                   {260.0 + Draw(s, 7, -10, 10), 19.0 + Draw(s, 8, -0.5, 0.5)}};
  o.wind.speed_mps = 5.0 + Draw(s, 9, -1.0, 1.0);
  o.wind.from_direction_deg = Draw(s, 10, 0.0, 360.0);
  o.wind.reference_height_m = 50.0;
  // Sensor noise as the flight tests use it: white noise at 200 Hz of a real INS's quoted
  // accuracy would be 0.1 m/s of wind by itself, while real INS errors are slow.
  o.sensors.noise = c.noise;
  o.sensors.ins.velocity_noise_mps = 0.01;
  o.sensors.ins.pitch_roll_noise_deg = 0.02;
  o.sensors.ins.heading_noise_deg = 0.05;
  o.sensors.probe_daq.noise_pa = 0.5;
  o.sensors.ins.gps_time = c.ins_gps_time;
  o.sensors.autopilot.airspeed_lag_s = c.reference_lag_s;
  // Crystal clocks: tens of ppm.
  o.sensors.probe_daq.clock.drift_ppm = Draw(s, 11, -30.0, 30.0);
  o.sensors.ins.clock.drift_ppm = Draw(s, 12, -10.0, 10.0);
  o.sensors.autopilot.clock.drift_ppm = Draw(s, 13, -20.0, 20.0);
  switch (c.scenario) {
    case Scenario::kLaminarOrbit:
      break;
    case Scenario::kTurbulentOrbit:
      // Ten minutes: in turbulence the conditioned means need laps (issue 6's 620 s orbit).
      o.duration_s = 600.0;
      o.trajectory.airspeed_changes.push_back({360.0 + Draw(s, 15, -10, 10), 17.5});
      o.trajectory.airspeed_changes.push_back({460.0 + Draw(s, 16, -10, 10), 19.5});
      o.wind.turbulence = Turbulence();
      break;
    case Scenario::kSteppedTurbulent:
      o.duration_s = 620.0;
      o.trajectory.kind = sim::TrajectoryKind::kSteppedOrbits;
      o.trajectory.levels = {{40.0, 200.0}, {100.0, 200.0}, {160.0, 200.0}};
      o.trajectory.climb_rate_mps = 2.0;
      o.trajectory.airspeed_changes.clear();
      o.wind.turbulence = Turbulence();
      break;
    case Scenario::kRacetrack:
      o.duration_s = 500.0;
      o.trajectory.kind = sim::TrajectoryKind::kRacetrack;
      o.trajectory.leg_length_m = 1200.0;
      o.trajectory.leg_heading_deg = Draw(s, 14, 0.0, 180.0);
      break;
  }
  if (c.duration_s > 0.0) o.duration_s = c.duration_s;
  switch (c.biases) {
    case Biases::kNone:
      o.biases = {};
      break;
    case Biases::kPaper000:
      o.biases = sim::BiasOptions::Paper000();
      break;
    case Biases::kTableOne:
      o.biases = {-3.9, 0.78, 1.3, 1.15, 2.6};  // paper 000 Table 1, sUAS 2 at 10:10 MDT
      break;
  }
  return o;
}

namespace {

// A flight folder ready for the pipeline: its configuration, the calibration of its probe and
// its truth.
struct Prepared {
  std::filesystem::path dir;
  flight::FlightConfig config;
  ProbeCalibration calibration;
  sim::TruthFile truth;
};

std::filesystem::path CaseFolder(const CaseSettings& c) {
  if (!c.keep_directory.empty()) {
    return std::filesystem::path(c.keep_directory) /
           (std::string(ToString(c.scenario)) + "-" + std::string(ToString(c.biases)) + "-lag" +
            std::to_string(static_cast<int>(std::lround(1000.0 * c.reference_lag_s))) + "ms-seed" +
            std::to_string(c.seed));
  }
  return std::filesystem::temp_directory_path() /
         ("probecal-study-" + std::to_string(::getpid()) + "-" +
          std::to_string(g_case_counter.fetch_add(1)));
}

Result<Prepared> PrepareOwn(const CaseSettings& settings) {
  const sim::FlightSimulationOptions options = MakeOptions(settings);
  auto flight = sim::SimulateFlight(options);
  if (!flight) return std::unexpected(flight.error());
  Prepared p;
  p.dir = CaseFolder(settings);
  std::filesystem::remove_all(p.dir);
  auto fit = calibration::WriteSyntheticFlightFiles(*flight, p.dir, {});
  if (!fit) return std::unexpected(fit.error());
  auto config = flight::ReadFlightConfig(p.dir / "flight.json");
  if (!config) return std::unexpected(config.error());
  p.config = std::move(*config);
  p.calibration = fit->calibration;
  p.truth.truth = flight->truth;
  p.truth.clocks = flight->clocks;
  p.truth.biases = options.biases;
  return p;
}

// The independent generator (tests/independent) run as a program; its probe.pcf fitted as a
// wind tunnel would (the library's default fit).
Result<Prepared> PrepareIndependent(const CaseSettings& settings) {
  static const char* kScenario[] = {"orbit-laminar", "orbit-turbulent", "stepped-turbulent",
                                    "racetrack-laminar"};
  Prepared p;
  p.dir = CaseFolder(settings);
  std::filesystem::remove_all(p.dir);
  std::string command =
      "'" + settings.independent_generator + "' -o '" + p.dir.string() + "' --scenario " +
      kScenario[static_cast<int>(settings.scenario)] + " --seed " + std::to_string(settings.seed) +
      " --reference-lag " + std::to_string(settings.reference_lag_s) + " --biases " +
      std::string(settings.biases == Biases::kTableOne ? "table1" : ToString(settings.biases)) +
      " --ins-gps-time " + (settings.ins_gps_time ? "on" : "off") + " --noise " +
      (settings.noise ? "on" : "off") + " > /dev/null 2>&1";
  if (settings.duration_s > 0.0) command += " --duration " + std::to_string(settings.duration_s);
  if (std::system(command.c_str()) != 0) {
    return MakeError(ErrorCode::kIo, "the independent generator failed: " + command);
  }
  auto pcf = calibration::ReadPcfFile(p.dir / "probe.pcf");
  if (!pcf) return std::unexpected(pcf.error());
  const ProbeDescription probe = calibration::ProbeFromPcf(*pcf);
  calibration::FitOptions fit_options;
  fit_options.method = SurfaceMethod::kPolynomial;  // as the issue 24 studies were measured
  auto fit = calibration::FitProbeCalibration(
      probe, {calibration::SpeedDataFromPcf(*pcf, probe.ports)}, fit_options);
  if (!fit) return std::unexpected(fit.error());
  p.calibration = fit->calibration;
  auto config = flight::ReadFlightConfig(p.dir / "flight.json");
  if (!config) return std::unexpected(config.error());
  p.config = std::move(*config);
  auto bytes = ReadFileBytes(p.dir / "truth.csv");
  if (!bytes) return std::unexpected(bytes.error());
  auto truth = sim::ReadTruthCsv(*bytes);
  if (!truth) return std::unexpected(truth.error());
  p.truth = std::move(*truth);
  return p;
}

const sim::ClockTruth* FindTruthClock(const sim::TruthFile& t, std::string_view sensor) {
  for (const sim::ClockTruth& c : t.clocks) {
    if (c.sensor == sensor) return &c;
  }
  return nullptr;
}

}  // namespace

CaseResult RunFlightCase(const CaseSettings& settings) {
  CaseResult out;
  out.settings = settings;
  const auto fail = [&](const Error& e) {
    out.error = e.ToString();
    return out;
  };
  auto prepared =
      settings.independent_generator.empty() ? PrepareOwn(settings) : PrepareIndependent(settings);
  if (!prepared) return fail(prepared.error());
  const std::filesystem::path dir = prepared->dir;
  flight::FlightConfig* config = &prepared->config;
  const ProbeCalibration& calibration = prepared->calibration;
  const sim::TruthFile& truth = prepared->truth;
  const sim::ClockTruth* ap = FindTruthClock(truth, "autopilot");
  // t0 of the clock lines (reading - offset), not the first truth row: another generator's rows
  // start on its INS grid, up to a sample after t0.
  const double start_unix_s = ap != nullptr ? ap->reading_at_start_s - ap->offset_s
                              : truth.truth.time_unix_s.empty() ? 0.0
                                                                : truth.truth.time_unix_s[0];
  const sim::ClockTruth* daq = FindTruthClock(truth, "probe_daq");
  if (settings.true_probe_offset && ap != nullptr && daq != nullptr) {
    // reference = r_ap + (1 + d_ap) t, stream = r_daq + (1 + d_daq) t.
    const double ratio = (1.0 + 1e-6 * ap->drift_ppm) / (1.0 + 1e-6 * daq->drift_ppm);
    config->alignment.probe_daq.method = flight::StreamAlignment::Method::kFixed;
    config->alignment.probe_daq.offset_s = ap->reading_at_start_s - ratio * daq->reading_at_start_s;
    config->alignment.probe_daq.drift_ppm = 1e6 * (ratio - 1.0);
  }
  auto streams = flight::LoadFlightStreams(*config);
  if (!streams) return fail(streams.error());
  auto aligned = flight::AlignFlight(*config, *streams, calibration);
  if (settings.keep_directory.empty()) std::filesystem::remove_all(dir);
  if (!aligned) return fail(aligned.error());
  auto wind = flight::ComputeFlightWind(*config, *aligned, calibration);
  if (!wind) return fail(wind.error());
  auto cmp = flight::CompareWithTruth(wind->wind, *aligned, truth, 8.0);
  if (!cmp) return fail(cmp.error());
  out.wind_rmse = {cmp->east.rmse, cmp->north.rmse, cmp->up.rmse};
  for (const flight::OffsetError& e : cmp->offsets) {
    OffsetResult* r = e.stream == "probe_daq" ? &out.probe : e.stream == "ins" ? &out.ins : nullptr;
    if (r == nullptr) continue;
    r->error_s = e.error_s;
    r->max_error_s = e.max_error_s;
    r->uncertainty_s = e.uncertainty_s;
  }
  for (const flight::ClockOffset& c : aligned->offsets) {
    if (c.stream != "probe_daq") continue;
    out.reference_tau_s = c.reference_time_constant_s;
    out.reference_tau_sigma_s = c.reference_time_constant_uncertainty_s;
    const double true_offset = c.offset_s - out.probe.error_s;
    for (const flight::OffsetEstimate& e : c.estimates) {
      const int k = e.source == "autopilot airspeed" ? 0 : e.source == "wind triangle" ? 1 : -1;
      if (k < 0) continue;
      out.probe_estimates[k].error_s = e.offset_s - true_offset;
      out.probe_estimates[k].uncertainty_s = e.uncertainty_s;
      out.probe_estimate_used[k] = e.used;
    }
  }
  if (ap != nullptr) {
    // UTC - boot at the tie's centre b: UTC = t0 + (b - r0) / (1 + d).
    const double b = aligned->utc.centre_s;
    const double true_offset =
        start_unix_s + (b - ap->reading_at_start_s) / (1.0 + 1e-6 * ap->drift_ppm) - b;
    out.utc.error_s = aligned->utc.offset_s - true_offset;
    out.utc.uncertainty_s = aligned->utc_uncertainty_s;
    out.utc.max_error_s = std::abs(out.utc.error_s);
  }
  out.warnings = aligned->warnings;
  if (settings.profile) {
    ProfileErrors(wind->wind, *aligned, truth.truth, out.levels, out.worst_tke_error,
                  out.worst_stress_error);
  }
  if (settings.correct) {
    const auto t0 = std::chrono::steady_clock::now();
    auto s = bias::EstimateBiases(*config, *aligned, calibration, settings.correction);
    out.correction_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!s) return fail(s.error());
    auto corrected = flight::ComputeFlightWind(*config, *aligned, calibration, s->parameters);
    if (!corrected) return fail(corrected.error());
    auto c2 = flight::CompareWithTruth(corrected->wind, *aligned, truth, 8.0);
    if (!c2) return fail(c2.error());
    out.corrected_rmse = {c2->east.rmse, c2->north.rmse, c2->up.rmse};
    if (settings.profile) {
      int levels = 0;
      ProfileErrors(corrected->wind, *aligned, truth.truth, levels, out.worst_tke_error_corrected,
                    out.worst_stress_error_corrected);
    }
    double sum = 0.0;
    std::size_t n = 0;
    const auto& a = wind->wind;
    const auto& b = corrected->wind;
    for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
      const double d = std::pow(b.eastward[i] - a.eastward[i], 2) +
                       std::pow(b.northward[i] - a.northward[i], 2) +
                       std::pow(b.upward[i] - a.upward[i], 2);
      if (!std::isfinite(d)) continue;
      sum += d / 3.0;
      ++n;
    }
    out.correction_change_rms = n > 0 ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
    out.estimate = bias::ToArray(s->parameters);
    out.uncertainty = bias::Uncertainty(*s);
    const sim::BiasOptions& t = truth.biases;
    // dt relative to the probe clock the alignment found: the sample stamped t holds the flow of
    // t - dt_s, and an offset found e late moves it to t + e, so what remains is dt_s + e (with
    // the project's own alignment a 2.6 s dt is mostly taken up by the clock tie).
    const double taken_up = settings.true_probe_offset ? 0.0 : out.probe.error_s;
    out.truth = {t.dtheta_deg, t.dphi_deg, t.dgamma_deg, t.zeta, t.dt_s + taken_up};
    for (int k = 0; k < bias::kParameters; ++k) {
      out.applied[static_cast<std::size_t>(k)] = s->decisions[static_cast<std::size_t>(k)].applied;
      out.reasons[static_cast<std::size_t>(k)] = s->decisions[static_cast<std::size_t>(k)].reason;
      out.significance[static_cast<std::size_t>(k)] =
          s->decisions[static_cast<std::size_t>(k)].significance;
    }
    out.correction_warnings = s->warnings;
  }
  out.ok = true;
  return out;
}

}  // namespace probecal::study
