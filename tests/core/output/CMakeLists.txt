# Tests of core/src/output (probecal_add_gtest(probecal_output_tests ...)).
