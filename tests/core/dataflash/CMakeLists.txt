# Tests of core/src/dataflash (probecal_add_gtest(probecal_dataflash_tests ...)).
