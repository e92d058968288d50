# The bad-input suite (issue 17, docs/bad-input.md): a table of careless and hostile uses of every
# command, each run against the real executable. One process per shard (the shared fixtures are
# made once per process), so ctest -j runs the shards side by side.
add_executable(probecal_bad_input_tests bad_input_test.cpp bad_input_case.cpp)
target_link_libraries(probecal_bad_input_tests PRIVATE GTest::gtest)
target_compile_definitions(probecal_bad_input_tests PRIVATE
  PROBECAL_TEST_DATA_DIR="${PROBECAL_TEST_DATA_DIR}"
  PROBECAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PROBECAL_EXE="$<TARGET_FILE:probecal>")
probecal_target_defaults(probecal_bad_input_tests)
add_dependencies(probecal_bad_input_tests probecal)

set(_shards 4)
math(EXPR _last "${_shards} - 1")
foreach(_i RANGE ${_last})
  add_test(NAME bad_input.shard${_i} COMMAND probecal_bad_input_tests)
  set_tests_properties(bad_input.shard${_i} PROPERTIES
    ENVIRONMENT "GTEST_TOTAL_SHARDS=${_shards};GTEST_SHARD_INDEX=${_i}"
    TIMEOUT 1500)
endforeach()
