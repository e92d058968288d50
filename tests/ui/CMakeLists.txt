# Issue #8: the workstation's widgets driven on the offscreen platform against the simulated rig
# in virtual time (QtTest), and the live-plot benchmark's correctness side.
add_executable(probecal_ui_tests workstation_test.cpp)
set_target_properties(probecal_ui_tests PROPERTIES AUTOMOC ON)
target_link_libraries(probecal_ui_tests PRIVATE probecal::ui probecal::calibration Qt6::Test
                                                nlohmann_json::nlohmann_json)
target_compile_definitions(probecal_ui_tests PRIVATE PROBECAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
probecal_target_defaults(probecal_ui_tests)
add_test(NAME Ui.Workstation COMMAND probecal_ui_tests)
set_tests_properties(Ui.Workstation PROPERTIES
  ENVIRONMENT "QT_QPA_PLATFORM=offscreen;QT_QPA_FONTDIR=/usr/share/fonts/truetype/dejavu"
  TIMEOUT 600)

# Issue 23: the Rig panel at a real rig (configuration vs simulated, layout, move-to, Ctrl+Q).
add_executable(probecal_rig_panel_tests rig_panel_test.cpp)
set_target_properties(probecal_rig_panel_tests PROPERTIES AUTOMOC ON)
target_link_libraries(probecal_rig_panel_tests PRIVATE probecal::ui probecal::calibration Qt6::Test)
target_compile_definitions(probecal_rig_panel_tests PRIVATE PROBECAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
probecal_target_defaults(probecal_rig_panel_tests)
add_test(NAME Ui.RigPanel COMMAND probecal_rig_panel_tests)
set_tests_properties(Ui.RigPanel PROPERTIES
  ENVIRONMENT "QT_QPA_PLATFORM=offscreen;QT_QPA_FONTDIR=/usr/share/fonts/truetype/dejavu"
  TIMEOUT 600)
