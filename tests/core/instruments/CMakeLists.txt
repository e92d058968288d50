# Tests of core/src/instruments (probecal_add_gtest(probecal_instruments_tests ...)).
