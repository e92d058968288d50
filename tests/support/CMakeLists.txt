# Shared by the test suites and the benchmarks: the potential-flow hemisphere probe model.
add_library(probecal_test_support STATIC hemisphere_probe_model.cpp)
add_library(probecal::test_support ALIAS probecal_test_support)
target_include_directories(probecal_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(probecal_test_support PUBLIC probecal::core)
probecal_target_defaults(probecal_test_support)
