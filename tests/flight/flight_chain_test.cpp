// Issue 24 on a few seeds (the study command runs ten and more: docs/flight-chain-study.md):
// the flight chain with the effects real logs have (ArduPilot 4.x read-period airspeed means, a
// pitot behind the probe tip, a first-order lag of the autopilot airspeed, GPS records stamped
// after their fix, VN-300 packets with and without GPS time, drifting clocks) holds its numbers
// with the project's own alignment, and the bias correction never makes a flight worse.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "flight_study.hpp"

namespace probecal::study {
namespace {

double Worst(const std::array<double, 3>& rmse) { return std::max({rmse[0], rmse[1], rmse[2]}); }

void Print(const CaseResult& r) {
  std::printf(
      "%s seed %llu lag %.2f gps %d: probe %+.2f ms (max %.2f, sigma %.2f), tau %.3f, ins %+.3f "
      "ms (sigma %.3f), utc %+.3f ms, wind RMSE %.4f",
      std::string(ToString(r.settings.scenario)).c_str(),
      static_cast<unsigned long long>(r.settings.seed), r.settings.reference_lag_s,
      r.settings.ins_gps_time ? 1 : 0, 1e3 * r.probe.error_s, 1e3 * r.probe.max_error_s,
      1e3 * r.probe.uncertainty_s, r.reference_tau_s, 1e3 * r.ins.error_s,
      1e3 * r.ins.uncertainty_s, 1e3 * r.utc.error_s, Worst(r.wind_rmse));
  if (r.settings.correct) {
    std::printf(" -> corrected %.4f (change %.4f m/s rms)", Worst(r.corrected_rmse),
                r.correction_change_rms);
  }
  if (r.settings.profile) {
    std::printf(" | levels %d: k %.1f %% (corrected %.1f %%), stress %.1f %% (corrected %.1f %%)",
                r.levels, 100 * r.worst_tke_error, 100 * r.worst_tke_error_corrected,
                100 * r.worst_stress_error, 100 * r.worst_stress_error_corrected);
  }
  std::printf("\n");
  for (const auto& w : r.warnings) std::printf("  warning: %s\n", w.c_str());
}

TEST(FlightChain, Issue24ProbeClockHoldsWhateverTheReferenceLag) {
  // Laminar (the wind triangle ties the probe to the INS) and turbulent (the autopilot airspeed,
  // its lag estimated): the probe's clock within 5 ms over the whole flight and within 3 reported
  // sigma, the UTC tie within 0.5 ms, the INS by its GPS time within 2 ms, the wind within
  // 0.03 m/s of the truth per component (sensor noise on).
  for (Scenario scenario : {Scenario::kLaminarOrbit, Scenario::kTurbulentOrbit}) {
    for (double lag : {0.0, 0.3, 0.5}) {
      CaseSettings c;
      c.scenario = scenario;
      c.seed = 3;
      c.reference_lag_s = lag;
      const CaseResult r = RunFlightCase(c);
      ASSERT_TRUE(r.ok) << r.error;
      Print(r);
      EXPECT_LE(std::abs(r.probe.max_error_s), 0.005);
      EXPECT_LE(std::abs(r.probe.error_s), 3.0 * r.probe.uncertainty_s);
      EXPECT_LE(std::abs(r.utc.error_s), 0.0005);
      EXPECT_LE(std::abs(r.ins.max_error_s), 0.002);
      EXPECT_LE(Worst(r.wind_rmse), 0.03);
      if (lag > 0.0) {
        EXPECT_NEAR(r.reference_tau_s, lag, 0.15);
      }
    }
  }
}

TEST(FlightChain, Issue24InsWithoutGpsTimeIsTiedByItsVelocities) {
  // A stepped orbit (one lap looks like the next: the velocities decide between the peaks).
  for (Scenario scenario : {Scenario::kLaminarOrbit, Scenario::kSteppedTurbulent}) {
    CaseSettings c;
    c.scenario = scenario;
    c.seed = 4;
    c.ins_gps_time = false;
    const CaseResult r = RunFlightCase(c);
    ASSERT_TRUE(r.ok) << r.error;
    Print(r);
    EXPECT_LE(std::abs(r.ins.max_error_s), 0.005);
    EXPECT_LE(std::abs(r.ins.error_s), 3.0 * r.ins.uncertainty_s);
    EXPECT_LE(Worst(r.wind_rmse), 0.03);
  }
}

TEST(FlightChain, Issue24CorrectionLeavesABiasFreeFlightAlone) {
  // Bias-free, aligned by the project's own alignment: nothing is determined and significant, so
  // nothing is applied and the wind stays as it was.
  for (Scenario scenario : {Scenario::kLaminarOrbit, Scenario::kTurbulentOrbit}) {
    CaseSettings c;
    c.scenario = scenario;
    c.seed = 5;
    c.reference_lag_s = 0.3;
    c.correct = true;
    const CaseResult r = RunFlightCase(c);
    ASSERT_TRUE(r.ok) << r.error;
    Print(r);
    EXPECT_LE(r.correction_change_rms, 0.01);
    for (int k = 0; k < bias::kParameters; ++k) {
      if (r.applied[k]) {
        EXPECT_LE(std::abs(r.estimate[k] - r.truth[k]), 3.0 * r.uncertainty[k]) << k;
      }
    }
  }
}

TEST(FlightChain, Issue24DtThatDisagreesWithItsPartsIsHeld) {
  // A bias-free laminar racetrack (seed 10 of the study): the whole segment's dt scan found a
  // minimum at -0.25 s "at 4.4 sigma" while each of its three parts put dt at +2 ms, and it was
  // applied. dt is held now, named as not determined against its parts, and the wind unchanged.
  CaseSettings c;
  c.scenario = Scenario::kRacetrack;
  c.seed = 10;
  c.reference_lag_s = 0.3;
  c.correct = true;
  const CaseResult r = RunFlightCase(c);
  ASSERT_TRUE(r.ok) << r.error;
  Print(r);
  EXPECT_FALSE(r.applied[bias::kDeltaT]);
  EXPECT_NE(r.reasons[bias::kDeltaT].find("disjoint parts"), std::string::npos)
      << r.reasons[bias::kDeltaT];
  EXPECT_LE(r.correction_change_rms, 0.01);
}

TEST(FlightChain, Issue24CorrectionRecoversTheBiasesItApplies) {
  // Paper 000's biases on a laminar orbit, Table-1's on a turbulent one, the probe tied by its
  // true clock (the injected dt stays for the correction): every applied parameter within 3
  // reported sigma of the truth, dphi named not determined on the orbit; laminar dtheta and
  // dgamma within 0.1 deg, zeta 0.002, dt 5 ms; the turbulent wind within 0.10 m/s.
  struct Case {
    Scenario scenario;
    Biases biases;
  };
  for (const Case& k : {Case{Scenario::kLaminarOrbit, Biases::kPaper000},
                        Case{Scenario::kTurbulentOrbit, Biases::kTableOne}}) {
    CaseSettings c;
    c.scenario = k.scenario;
    c.biases = k.biases;
    c.seed = 6;
    c.true_probe_offset = true;
    c.correct = true;
    const CaseResult r = RunFlightCase(c);
    ASSERT_TRUE(r.ok) << r.error;
    Print(r);
    for (int p = 0; p < bias::kParameters; ++p) {
      std::printf("  %d: %s %.5g (u %.3g, true %.5g) %s\n", p, r.applied[p] ? "applied" : "held",
                  r.estimate[p], r.uncertainty[p], r.truth[p], r.reasons[p].c_str());
      // (The study checks 2 sigma on 9 of 10 seeds; one seed here, so 3.)
      if (r.applied[p]) {
        EXPECT_LE(std::abs(r.estimate[p] - r.truth[p]), 3.0 * r.uncertainty[p]) << p;
      }
    }
    EXPECT_FALSE(r.applied[bias::kDeltaPhi]);
    EXPECT_TRUE(r.applied[bias::kDeltaTheta]);
    EXPECT_TRUE(r.applied[bias::kDeltaGamma]);
    EXPECT_TRUE(r.applied[bias::kZeta]);
    if (k.scenario == Scenario::kLaminarOrbit) {
      EXPECT_NEAR(r.estimate[bias::kDeltaTheta], r.truth[bias::kDeltaTheta], 0.1);
      EXPECT_NEAR(r.estimate[bias::kDeltaGamma], r.truth[bias::kDeltaGamma], 0.1);
      EXPECT_NEAR(r.estimate[bias::kZeta], r.truth[bias::kZeta], 0.002);
      EXPECT_TRUE(r.applied[bias::kDeltaT]);
      EXPECT_NEAR(r.estimate[bias::kDeltaT], r.truth[bias::kDeltaT], 0.005);
    } else {
      EXPECT_LE(Worst(r.corrected_rmse), 0.10);
    }
  }
}

TEST(FlightChain, Issue24SteppedProfilesWithTheProjectsOwnAlignment) {
  // A bias-free stepped turbulent flight, no fixed offsets: k within 5 % of the truth at every
  // level and every stress within 10 % of the largest, before and after the correction.
  CaseSettings c;
  c.scenario = Scenario::kSteppedTurbulent;
  c.seed = 7;
  c.reference_lag_s = 0.3;
  c.profile = true;
  c.correct = true;
  const CaseResult r = RunFlightCase(c);
  ASSERT_TRUE(r.ok) << r.error;
  Print(r);
  EXPECT_EQ(r.levels, 3);
  EXPECT_LE(r.worst_tke_error, 0.05);
  EXPECT_LE(r.worst_stress_error, 0.10);
  EXPECT_LE(r.worst_tke_error_corrected, 0.05);
  EXPECT_LE(r.worst_stress_error_corrected, 0.10);
}

}  // namespace
}  // namespace probecal::study
