# Tests of core/src/logs (probecal_add_gtest(probecal_logs_tests ...)).
