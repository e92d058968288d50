# The `probecal` executable: the workstation window with no command, headless subcommands on
# QCoreApplication otherwise.
add_executable(probecal
  main.cpp
  cli_support.cpp
  cmd_apply.cpp
  cmd_calibration_io.cpp
  cmd_export.cpp
  cmd_fit.cpp
  cmd_fit_store.cpp
  cmd_flight.cpp
  cmd_flight_correct.cpp
  cmd_flight_profile.cpp
  cmd_gui.cpp
  gui_tour.cpp
  cmd_report.cpp
  flight_support.cpp
  flight_evidence.cpp
  cmd_log.cpp
  cmd_probe.cpp
  cmd_rig.cpp
  cmd_simulate_flight.cpp
  cmd_simulate_rig.cpp
  cmd_step_response.cpp
  cmd_survey.cpp
  cmd_sweep.cpp
  sweep_lock.cpp
  fit_options.cpp
  store_support.cpp
)
target_link_libraries(probecal PRIVATE probecal::ui probecal::calibration probecal::traverse
                                       probecal::core Qt6::Core
                                       nlohmann_json::nlohmann_json)
target_compile_definitions(probecal PRIVATE PROBECAL_VERSION="${PROJECT_VERSION}")
probecal_target_defaults(probecal)
