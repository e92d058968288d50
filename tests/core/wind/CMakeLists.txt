# Tests of core/src/wind (probecal_add_gtest(probecal_wind_tests ...)).
