# Tests of core/src/signal (probecal_add_gtest(probecal_signal_tests ...)).
