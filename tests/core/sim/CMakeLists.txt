# Tests of core/src/sim (probecal_add_gtest(probecal_sim_tests ...)).
