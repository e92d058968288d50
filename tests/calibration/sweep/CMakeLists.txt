# Issue #4: sweep plans, reduction, the runner on the simulated rig; the rig session (#8).
probecal_add_gtest(probecal_sweep_tests
  SOURCES
    sweep_plan_test.cpp
    sweep_reduction_test.cpp
    sweep_runner_test.cpp
    rig_session_test.cpp
    dwell_comparison.cpp
    dwell_comparison_test.cpp
  LIBS probecal::calibration probecal::traverse probecal::core)
target_compile_definitions(probecal_sweep_tests PRIVATE PROBECAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
