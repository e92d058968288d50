# The workstation's widgets driven on the offscreen platform against the simulated rigs in virtual
# time (QtTest): one executable and one ctest entry per test file.
function(probecal_add_qtest target test_name source)
  add_executable(${target} ${source})
  set_target_properties(${target} PROPERTIES AUTOMOC ON)
  target_link_libraries(${target} PRIVATE probecal::ui probecal::calibration Qt6::Test ${ARGN})
  target_compile_definitions(${target} PRIVATE PROBECAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  probecal_target_defaults(${target})
  add_test(NAME ${test_name} COMMAND ${target})
  set_tests_properties(${test_name} PROPERTIES
    ENVIRONMENT "QT_QPA_PLATFORM=offscreen;QT_QPA_FONTDIR=/usr/share/fonts/truetype/dejavu"
    TIMEOUT 600)
endfunction()

# Issue #8: sweep, fit, library, flight panels and the e-stop latency; the live-plot benchmark's
# correctness side.
probecal_add_qtest(probecal_ui_tests Ui.Workstation workstation_test.cpp
                   nlohmann_json::nlohmann_json)
# Issue 20: the plots' geometry (legends, masks, bins) and their PNG/PDF export.
probecal_add_qtest(probecal_plot_geometry_tests Ui.PlotGeometry plot_geometry_test.cpp)
# Issue 20: every panel at 1400 x 900 and the flight report's plots (placeholders, legends, points
# inside their axes, tables that fit).
probecal_add_qtest(probecal_layout_geometry_tests Ui.LayoutGeometry layout_geometry_test.cpp
                   nlohmann_json::nlohmann_json)
# Issue 23: the Rig panel at a real rig (configuration vs simulated, layout, move-to, e-stop on
# VXM and GRBL, Ctrl+Q).
probecal_add_qtest(probecal_rig_panel_tests Ui.RigPanel rig_panel_test.cpp)
