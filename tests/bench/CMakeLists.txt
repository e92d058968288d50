# Google Benchmark programs (timing only: nothing here is registered with ctest).
# Measure in a Release build; see docs/PERFORMANCE.md for the command and the results.
add_executable(probecal_bench
  apply_bench.cpp
  fit_bench.cpp
  synthetic_probe.cpp)
target_link_libraries(probecal_bench PRIVATE
  probecal::calibration probecal::core probecal::test_support benchmark::benchmark_main)
target_compile_definitions(probecal_bench PRIVATE
  PROBECAL_TEST_DATA_DIR="${PROBECAL_TEST_DATA_DIR}")
probecal_target_defaults(probecal_bench)

# Virtual-time sweep comparison (issue #4 acceptance 2): a bench command, not Google Benchmark.
add_executable(probecal_sweep_dwell_bench
  sweep_dwell_bench.cpp
  ../calibration/sweep/dwell_comparison.cpp)
target_link_libraries(probecal_sweep_dwell_bench PRIVATE probecal::calibration probecal::traverse
                                                         probecal::core)
target_compile_definitions(probecal_sweep_dwell_bench PRIVATE
  PROBECAL_TEST_DATA_DIR="${PROBECAL_TEST_DATA_DIR}")
probecal_target_defaults(probecal_sweep_dwell_bench)

# Flight-side signal tools and the wind equation (core only).
add_executable(probecal_signal_bench signal_bench.cpp)
target_link_libraries(probecal_signal_bench PRIVATE probecal::core benchmark::benchmark_main)
probecal_target_defaults(probecal_signal_bench)

# DataFlash reader throughput on the real logs (core only).
add_executable(probecal_dataflash_bench dataflash_bench.cpp)
target_link_libraries(probecal_dataflash_bench PRIVATE probecal::core benchmark::benchmark_main)
target_compile_definitions(probecal_dataflash_bench PRIVATE
  PROBECAL_TEST_DATA_DIR="${PROBECAL_TEST_DATA_DIR}")
probecal_target_defaults(probecal_dataflash_bench)

# Instrument file readers (probe DAQ CSV at 20 min x 1 kHz, sonic CSV, VN-300 stream).
add_executable(probecal_instruments_bench instruments_bench.cpp)
target_link_libraries(probecal_instruments_bench PRIVATE probecal::core benchmark::benchmark_main)
probecal_target_defaults(probecal_instruments_bench)

# Wind product files (NetCDF and CSV): write and read speed, file size.
add_executable(probecal_output_bench
  output_bench.cpp
  ../core/output/wind_test_series.cpp)
target_link_libraries(probecal_output_bench PRIVATE probecal::core benchmark::benchmark_main)
probecal_target_defaults(probecal_output_bench)

# The synthetic flight (20 minutes, 1 kHz DAQ, 200 Hz INS).
add_executable(probecal_sim_bench sim_bench.cpp)
target_link_libraries(probecal_sim_bench PRIVATE probecal::core benchmark::benchmark_main)
probecal_target_defaults(probecal_sim_bench)

# PX4 ULog reader parse speed (MB/s of input): core only.
add_executable(probecal_ulog_bench ulog_bench.cpp)
target_link_libraries(probecal_ulog_bench PRIVATE probecal::core benchmark::benchmark_main)
target_compile_definitions(probecal_ulog_bench PRIVATE
  PROBECAL_TEST_DATA_DIR="${PROBECAL_TEST_DATA_DIR}")
probecal_target_defaults(probecal_ulog_bench)

# Live plotting of 6 channels at 1 kHz on the GUI's path (issue #8 acceptance 3): a bench command.
add_executable(probecal_live_plot_bench live_plot_bench.cpp)
target_link_libraries(probecal_live_plot_bench PRIVATE probecal::ui Qt6::Widgets)
probecal_target_defaults(probecal_live_plot_bench)

# The flight chain over many seeds (issue 24): a study command, docs/flight-chain-study.md.
add_executable(probecal_flight_chain_study flight_chain_study.cpp)
target_link_libraries(probecal_flight_chain_study PRIVATE probecal_flight_study)
probecal_target_defaults(probecal_flight_chain_study)
