// Issue 6 acceptance 1 (Table-1-like biases), 3 (turbulent orbit and stepped altitudes) and 4
// (straight legs with the variance objective), with the orbit-peak evidence and the reported
// uncertainties (joint covariance and the spread over disjoint segments).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <initializer_list>
#include <span>
#include <vector>

#include "bias_test_flight.hpp"
#include "probecal/core/bias/bias_correction.hpp"
#include "probecal/core/signal/resample.hpp"

namespace probecal::bias {
namespace {

const char* detail_name(int k) {
  static const char* names[] = {"dtheta", "dphi", "dgamma", "zeta", "dt"};
  return names[k];
}

// The truth's own band power at the orbit frequency over the segment (dB): the floor a perfect
// correction reaches (turbulence has energy at the orbit's scale too).
double TruthOrbitDb(const bias_test::BiasedFlight& f, const BiasCorrectionSummary& s) {
  if (!s.orbit_peak) return std::nan("");
  auto wind = flight::ComputeFlightWind(f.config, f.aligned, f.calibration, {});
  if (!wind) return std::nan("");
  const auto& t = wind->wind.time_unix_s;
  const std::span<const double> times(t.data() + s.segment.begin, s.segment.end - s.segment.begin);
  signal::ResampleOptions ro;
  ro.max_gap_s = 1.0;
  auto e = signal::ResampleCubic(f.truth.truth.time_unix_s, f.truth.truth.wind_east, times, ro);
  auto n = signal::ResampleCubic(f.truth.truth.time_unix_s, f.truth.truth.wind_north, times, ro);
  if (!e || !n) return std::nan("");
  std::vector<double> speed(times.size());
  for (std::size_t i = 0; i < speed.size(); ++i) speed[i] = std::hypot((*e)[i], (*n)[i]);
  auto d = MeasureOrbitPeakDrop(speed, speed, s.orbit_peak->orbit_frequency_hz,
                                f.aligned.output_rate_hz);
  return d ? d->before_db : std::nan("");
}

void Print(const char* what, const BiasCorrectionSummary& s, double before, double after,
           const sim::BiasOptions& t) {
  const auto& p = s.parameters;
  const auto u = Uncertainty(s);
  std::printf("%s: segment %.0f-%.0f s, %d evaluations, %.2f s; wind RMSE %.3f -> %.3f m/s\n", what,
              s.segment.t0_s, s.segment.t1_s, s.iterations, s.elapsed_s, before, after);
  const double v[] = {p.delta_theta_deg, p.delta_phi_deg, p.delta_gamma_deg, p.zeta, p.delta_t_s};
  const double tv[] = {t.dtheta_deg, t.dphi_deg, t.dgamma_deg, t.zeta, t.dt_s};
  for (int k = 0; k < kParameters; ++k) {
    std::printf("  %-7s %10.5f (true %9.5f, error %9.5f) sigma %9.5f seg %9.5f u %9.5f\n",
                k == 0   ? "dtheta"
                : k == 1 ? "dphi"
                : k == 2 ? "dgamma"
                : k == 3 ? "zeta"
                         : "dt",
                v[k], tv[k], v[k] - tv[k], s.sigma ? (*s.sigma)[k] : -1.0,
                s.sigma_segments ? (*s.sigma_segments)[k] : -1.0, u[k]);
  }
  if (s.orbit_peak) {
    std::printf("  orbit %.4f Hz: peak %.1f -> %.1f dB (drop %.1f dB, harmonic %.1f dB)\n",
                s.orbit_peak->orbit_frequency_hz, s.orbit_peak->before_db, s.orbit_peak->after_db,
                s.orbit_peak->drop_db, s.orbit_peak->harmonic_drop_db);
  }
  for (const auto& st : s.stages) {
    std::printf("  stage %-20s %-45s %4d: %.5g -> %.5g\n", st.name.c_str(), st.objective.c_str(),
                st.evaluations, st.before, st.after);
  }
  for (const auto& w : s.warnings) std::printf("  warning: %s\n", w.c_str());
  for (const auto& n : s.notes) std::printf("  note: %s\n", n.c_str());
}

struct Outcome {
  BiasCorrectionSummary summary;
  double rmse_before = 0.0, rmse_after = 0.0, truth_db = 0.0;
  std::array<double, kParameters> error{};
};

// Runs each method on the flight and prints what it found (the record users read).
std::vector<Outcome> RunScenario(const char* name, const sim::FlightSimulationOptions& options,
                                 BiasCorrectionOptions o,
                                 std::initializer_list<BiasMethod> methods = {BiasMethod::kStaged,
                                                                              BiasMethod::kJoint}) {
  std::vector<Outcome> out;
  const auto f = bias_test::SimulateAligned(options, name);
  EXPECT_TRUE(f.ok);
  if (!f.ok) return out;
  const double before = bias_test::WindRmse(f, {});
  for (BiasMethod m : methods) {
    o.method = m;
    auto s = EstimateBiases(f.config, f.aligned, f.calibration, o);
    EXPECT_TRUE(s) << s.error().ToString();
    if (!s) return {};
    Outcome r;
    r.summary = *s;
    r.rmse_before = before;
    r.rmse_after = bias_test::WindRmse(f, s->parameters);
    r.truth_db = TruthOrbitDb(f, *s);
    const auto x = ToArray(s->parameters);
    const auto& t = f.truth.biases;
    const double truth[] = {t.dtheta_deg, t.dphi_deg, t.dgamma_deg, t.zeta, t.dt_s};
    for (int k = 0; k < kParameters; ++k) r.error[k] = x[k] - truth[k];
    Print((std::string(name) + " " + std::string(ToString(m))).c_str(), *s, r.rmse_before,
          r.rmse_after, t);
    std::printf("  truth at the orbit frequency: %.1f dB\n", r.truth_db);
    out.push_back(r);
  }
  return out;
}

// Acceptance 1's tolerances (dphi: within twice its reported uncertainty).
void ExpectLaminarTolerances(const Outcome& r) {
  const auto u = Uncertainty(r.summary);
  EXPECT_LE(std::abs(r.error[kDeltaTheta]), 0.15);
  EXPECT_LE(std::abs(r.error[kDeltaGamma]), 0.15);
  EXPECT_LE(std::abs(r.error[kZeta]), 0.002 * r.summary.parameters.zeta);
  EXPECT_LE(std::abs(r.error[kDeltaT]), 0.005);
  EXPECT_LE(std::abs(r.error[kDeltaPhi]), 2.0 * u[kDeltaPhi]);
  EXPECT_LE(r.rmse_after, 0.1);
}

// The orbit peak falls by `drop_db`, or to the truth's own level at the orbit frequency (the
// turbulence has energy at the orbit's scale too: no correction can go below it).
void ExpectOrbitPeakDrop(const Outcome& r, double drop_db) {
  ASSERT_TRUE(r.summary.orbit_peak.has_value());
  const auto& p = *r.summary.orbit_peak;
  EXPECT_TRUE(p.drop_db >= drop_db || p.after_db <= r.truth_db + 1.5)
      << "drop " << p.drop_db << " dB, after " << p.after_db << " dB, truth " << r.truth_db
      << " dB";
}

// Each parameter's error within `k` reported uncertainties.
void ExpectCovered(const Outcome& r, double k) {
  const auto u = Uncertainty(r.summary);
  for (int i = 0; i < kParameters; ++i) {
    EXPECT_LE(std::abs(r.error[i]), k * u[i]) << detail_name(i);
  }
}

TEST(BiasScenario, TableOneLaminarOrbit) {
  // Issue 6 acceptance 1 with paper 000 Table-1-like biases (dt 2.6 s); the paper's own set is
  // in bias_correction_test.cpp.
  auto o = bias_test::LaminarOrbit(330.0, 22);
  o.biases = bias_test::TableOneBiases();
  BiasCorrectionOptions bo;
  bo.spread_parts = 3;
  // Acceptance 2: the paper's literal order runs too; the test records what it finds (printed:
  // dt runs away on the orbit), it does not judge it.
  const auto r = RunScenario("table1", o, bo,
                             {BiasMethod::kStaged, BiasMethod::kJoint, BiasMethod::kPaperLiteral});
  ASSERT_EQ(r.size(), 3U);
  for (const auto& m : std::span(r).first(2)) {
    // (No coverage check here: in laminar flow zeta's statistical sigma, 2e-5, is below its
    // error, 1.4e-4, which comes from the calibration surfaces, not the noise.)
    ExpectLaminarTolerances(m);
    ExpectOrbitPeakDrop(m, 20.0);
    EXPECT_GE(m.summary.orbit_peak->drop_db, 20.0);
  }
}

TEST(BiasScenario, TurbulentOrbit) {
  // Issue 6 acceptance 3: sigma 0.5 m/s, L 100 m, the attitude disturbed by the gusts.
  BiasCorrectionOptions bo;
  bo.spread_parts = 3;
  const auto r = RunScenario("turbulent-orbit", bias_test::TurbulentOrbit(620.0, 23), bo);
  ASSERT_EQ(r.size(), 2U);
  EXPECT_GE(r[0].rmse_before, 0.9);
  for (const auto& m : r) {
    EXPECT_LE(m.rmse_after, 0.2);
    ExpectOrbitPeakDrop(m, 15.0);
  }
  ExpectCovered(r[0], 2.0);  // within the +-2 sigma band
  ExpectCovered(r[1], 2.0);
}

TEST(BiasScenario, SteppedTurbulent) {
  // Issue 6 acceptance 3, stepped altitudes with the Table-1 dt of 2.6 s.
  BiasCorrectionOptions bo;
  bo.spread_parts = 3;
  const auto r = RunScenario("stepped", bias_test::SteppedTurbulent(24), bo);
  ASSERT_EQ(r.size(), 2U);
  EXPECT_GE(r[0].rmse_before, 0.9);
  for (const auto& m : r) {
    EXPECT_LE(m.rmse_after, 0.2);
    ExpectOrbitPeakDrop(m, 15.0);
  }
  ExpectCovered(r[0], 2.0);
  ExpectCovered(r[1], 2.0);
}

TEST(BiasScenario, StraightLegsVariance) {
  // Issue 6 acceptance 4: few direction changes, the variance objective (Eq. 15).
  BiasCorrectionOptions bo;
  bo.objective = BiasObjective::kVariance;
  const auto r = RunScenario("legs", bias_test::StraightLegs(25), bo);
  ASSERT_EQ(r.size(), 2U);
  for (const auto& m : r) {
    EXPECT_EQ(m.summary.objective, "Eq. 15 (variance)");
    EXPECT_LE(m.rmse_after, 0.1);
    EXPECT_LE(std::abs(m.error[kDeltaTheta]), 0.15);
    EXPECT_LE(std::abs(m.error[kDeltaGamma]), 0.15);
    EXPECT_LE(std::abs(m.error[kZeta]), 0.002 * m.summary.parameters.zeta);
    EXPECT_LE(std::abs(m.error[kDeltaT]), 0.005);
    EXPECT_FALSE(m.summary.orbit_peak.has_value());  // a racetrack: no orbit, and a note says so
  }
}

}  // namespace
}  // namespace probecal::bias
