# Calibration sweeps: plans, reduction of samples to points, the runner on the rig.
target_sources(probecal_calibration PRIVATE
  sweep_plan.cpp
  sweep_plan_expand.cpp
  sweep_reduction.cpp
  sweep_runner.cpp
  sweep_fit_data.cpp
  replay_probe.cpp
)
