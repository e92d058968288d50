// Issue 6 acceptance 1 (Table-1-like biases), 3 (turbulent orbit and stepped altitudes) and 4
// (straight legs with the variance objective), with the orbit-peak evidence and the reported
// uncertainties (joint covariance and the spread over disjoint segments).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "bias_test_flight.hpp"
#include "probecal/core/bias/bias_correction.hpp"
#include "probecal/core/signal/resample.hpp"

namespace probecal::bias {
namespace {

double WindRmse(const bias_test::BiasedFlight& f, const BiasParameters& b, double t0, double t1) {
  auto wind = flight::ComputeFlightWind(f.config, f.aligned, f.calibration, b);
  EXPECT_TRUE(wind) << wind.error().ToString();
  if (!wind) return 1e9;
  auto cmp = flight::CompareWithTruth(wind->wind, f.aligned, f.truth, 8.0);
  EXPECT_TRUE(cmp) << cmp.error().ToString();
  if (!cmp) return 1e9;
  (void)t0;
  (void)t1;
  return std::max({cmp->east.rmse, cmp->north.rmse, cmp->up.rmse});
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

void RunScenario(const char* name, const sim::FlightSimulationOptions& options,
                 BiasCorrectionOptions o) {
  const auto f = bias_test::SimulateAligned(options, name);
  ASSERT_TRUE(f.ok);
  for (BiasMethod m : {BiasMethod::kStaged, BiasMethod::kJoint}) {
    o.method = m;
    auto s = EstimateBiases(f.config, f.aligned, f.calibration, o);
    ASSERT_TRUE(s) << s.error().ToString();
    Print((std::string(name) + " " + std::string(ToString(m))).c_str(), *s, WindRmse(f, {}, 0, 0),
          WindRmse(f, s->parameters, 0, 0), f.truth.biases);
    std::printf("  truth at the orbit frequency: %.1f dB\n", TruthOrbitDb(f, *s));
  }
}

TEST(BiasScenario, TableOneLaminarOrbit) {
  auto o = bias_test::LaminarOrbit(330.0, 22);
  o.biases = bias_test::TableOneBiases();
  BiasCorrectionOptions bo;
  bo.spread_parts = 3;
  RunScenario("table1", o, bo);
}

TEST(BiasScenario, TurbulentOrbit) {
  BiasCorrectionOptions bo;
  bo.spread_parts = 3;
  RunScenario("turbulent-orbit", bias_test::TurbulentOrbit(620.0, 23), bo);
}

TEST(BiasScenario, SteppedTurbulent) {
  BiasCorrectionOptions bo;
  bo.spread_parts = 3;
  RunScenario("stepped", bias_test::SteppedTurbulent(24), bo);
}

TEST(BiasScenario, StraightLegsVariance) {
  BiasCorrectionOptions bo;
  bo.objective = BiasObjective::kVariance;
  RunScenario("legs", bias_test::StraightLegs(25), bo);
}

}  // namespace
}  // namespace probecal::bias
