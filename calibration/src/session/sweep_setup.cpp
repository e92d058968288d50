#include "probecal/calibration/sweep_setup.hpp"

#include <nlohmann/json.hpp>

#include "probecal/calibration/replay_probe.hpp"

namespace probecal::calibration {

std::string SweepConditionsJson(const SweepSetup& s) {
  return nlohmann::json{{"simulated", s.simulated},
                        {"seed", s.seed},
                        {"sim_probe", s.sim_probe},
                        {"sim_q_pa", s.sim_q_pa},
                        {"rig", nlohmann::json::parse(traverse::WriteRigConfig(s.rig))}}
      .dump();
}

Result<SweepSetup> SweepSetupFromRecord(const SweepRecord& r) {
  SweepSetup s;
  const std::string where = "sweep " + std::to_string(r.id);
  auto plan = ParseSweepPlan(r.plan_json, where + " plan");
  if (!plan) return std::unexpected(plan.error());
  s.plan = *plan;
  nlohmann::json c;
  try {
    c = nlohmann::json::parse(r.conditions_json);
    s.simulated = c.at("simulated").get<bool>();
    s.seed = c.at("seed").get<std::uint64_t>();
    s.sim_probe = c.at("sim_probe").get<std::string>();
    s.sim_q_pa = c.at("sim_q_pa").get<double>();
  } catch (const nlohmann::json::exception& e) {
    return MakeError(ErrorCode::kParse, where + ": stored conditions unreadable: " + e.what());
  }
  auto rig = traverse::ParseRigConfig(c["rig"].dump(), where + " rig");
  if (!rig) return std::unexpected(rig.error());
  s.rig = *rig;
  return s;
}

Result<SweepRecord> CreateSweepRecord(ProbeStore& store, const SweepSetup& setup,
                                      std::string_view probe_name, int planned_points) {
  auto probe = store.FindProbe(probe_name);
  if (!probe) {
    Error e = probe.error();
    e.message += " (add it with: probecal probe add NAME)";
    return std::unexpected(e);
  }
  auto rig_id = store.AddRigConfig(setup.rig.name, traverse::WriteRigConfig(setup.rig));
  if (!rig_id) return std::unexpected(rig_id.error());
  SweepRecord record;
  record.probe_id = probe->id;
  record.rig_config_id = *rig_id;
  record.plan_json = WriteSweepPlan(setup.plan);
  record.conditions_json = SweepConditionsJson(setup);
  record.source = setup.simulated ? "simulated rig" : "rig";
  record.planned_points = planned_points;
  return store.CreateSweep(record);
}

Result<std::unique_ptr<traverse::SimulatedRig>> StartSimulatedRig(const SweepSetup& setup,
                                                                  std::shared_ptr<Clock> clock) {
  traverse::SimulatedRigOptions o;
  o.rig = setup.rig;
  o.tunnel.seed = setup.seed;
  o.tunnel.dynamic_pressure_pa = setup.sim_q_pa;
  if (!setup.sim_probe.empty()) {
    auto probe = ReplayProbeFromPcf(setup.sim_probe);
    if (!probe) return std::unexpected(probe.error());
    o.probe = *probe;
  }
  return traverse::SimulatedRig::Start(o, std::move(clock));
}

}  // namespace probecal::calibration
