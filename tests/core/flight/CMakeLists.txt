# Tests of core/src/flight (probecal_add_gtest(probecal_flight_tests ...)).
