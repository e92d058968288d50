# libFuzzer targets for every parser (clang only; see docs/fuzzing.md). Built when
# PROBECAL_BUILD_FUZZERS is ON; every probecal target then carries coverage instrumentation
# (probecal_target_defaults) and the sanitizers from PROBECAL_SANITIZERS.
# Each target: tests/fuzz/<name>_fuzz.cpp, seed corpus in tests/fuzz/corpus/<name>/.
set(_probecal_fuzzers dataflash ulog vn300 imet probe_daq sonic flight_config wind_csv)
foreach(_name IN LISTS _probecal_fuzzers)
  set(_source "${CMAKE_CURRENT_SOURCE_DIR}/${_name}_fuzz.cpp")
  if(EXISTS "${_source}")
    add_executable(probecal_${_name}_fuzz "${_source}")
    target_link_libraries(probecal_${_name}_fuzz PRIVATE probecal::core)
    target_compile_options(probecal_${_name}_fuzz PRIVATE -fsanitize=fuzzer)
    target_link_options(probecal_${_name}_fuzz PRIVATE -fsanitize=fuzzer)
    probecal_target_defaults(probecal_${_name}_fuzz)
  endif()
endforeach()
