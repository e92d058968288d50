# probecal::ui: the desktop workstation's widgets (Qt Widgets + QCustomPlot). The only library
# that knows about widgets; it reaches devices only through calibration's RigSession, whose
# callbacks arrive here as queued signals. The report renderer (reports/) draws the same plots
# into PDF pages headless (QT_QPA_PLATFORM=offscreen).
add_library(probecal_ui
  src/plot_view.cpp
  src/legend_placement.cpp
  src/live_trace_plot.cpp
  src/rig_controller.cpp
  src/rig_panel.cpp
  src/stage_target_form.cpp
  src/sweep_panel.cpp
  src/sweep_panel_run.cpp
  src/sweep_panel_plots.cpp
  src/fit_panel.cpp
  src/probe_library_panel.cpp
  src/flight_panel.cpp
  src/flight_plots.cpp
  src/flight_report.cpp
  src/calibration_plots.cpp
  src/report_writer.cpp
  src/calibration_report.cpp
  src/main_window.cpp
  src/termination_signals.cpp
  include/probecal/ui/plot_view.hpp
  include/probecal/ui/legend_placement.hpp
  include/probecal/ui/live_trace_plot.hpp
  include/probecal/ui/rig_controller.hpp
  include/probecal/ui/rig_panel.hpp
  include/probecal/ui/stage_target_form.hpp
  include/probecal/ui/sweep_panel.hpp
  include/probecal/ui/fit_panel.hpp
  include/probecal/ui/probe_library_panel.hpp
  include/probecal/ui/flight_panel.hpp
  include/probecal/ui/flight_plots.hpp
  include/probecal/ui/main_window.hpp
  include/probecal/ui/termination_signals.hpp
)
add_library(probecal::ui ALIAS probecal_ui)
set_target_properties(probecal_ui PROPERTIES AUTOMOC ON)
target_include_directories(probecal_ui PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(probecal_ui
  PUBLIC probecal::calibration Qt6::Widgets QCustomPlotQt6::QCustomPlotQt6
  PRIVATE probecal::core Qt6::PrintSupport Qt6::Concurrent)
probecal_target_defaults(probecal_ui)
