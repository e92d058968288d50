# Tests of core/src/ulog (probecal_add_gtest(probecal_ulog_tests ...)).
