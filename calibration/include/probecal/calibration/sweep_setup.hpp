// What a sweep needs besides its points: the plan, the rig configuration and, for the simulated
// rig, the simulator's choices (seed, simulated probe, tunnel q). The setup is stored with the
// sweep (plan and conditions JSON) so that a resume, from the CLI or the GUI, runs exactly the
// sweep that was interrupted. Shared by `probecal sweep` and the RigSession of the GUI.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "probecal/calibration/probe_store.hpp"
#include "probecal/calibration/sweep_plan.hpp"
#include "probecal/core/clock.hpp"
#include "probecal/traverse/rig_config.hpp"
#include "probecal/traverse/simulated_rig.hpp"

namespace probecal::calibration {

struct SweepSetup {
  SweepPlan plan;
  traverse::RigConfig rig;
  bool simulated = false;
  std::uint64_t seed = 1;
  std::string sim_probe;  // PCF file of the simulated probe; empty: the hemisphere
  double sim_q_pa = 600.0;
};

// The conditions JSON stored with a sweep (simulator choices and the rig configuration).
std::string SweepConditionsJson(const SweepSetup& setup);
// The setup of a stored sweep (for a resume); a clear error names the sweep.
Result<SweepSetup> SweepSetupFromRecord(const SweepRecord& record);
// Creates the record of a new sweep of the library probe `probe_name` (its rig configuration
// added to the library), with `planned_points` points.
Result<SweepRecord> CreateSweepRecord(ProbeStore& store, const SweepSetup& setup,
                                      std::string_view probe_name, int planned_points);
// The in-process simulated rig of a setup (its probe, tunnel q and seed) on `clock`.
Result<std::unique_ptr<traverse::SimulatedRig>> StartSimulatedRig(const SweepSetup& setup,
                                                                  std::shared_ptr<Clock> clock);

}  // namespace probecal::calibration
