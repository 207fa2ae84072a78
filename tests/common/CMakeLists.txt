ecvgrasp_test(common_test SOURCES options_test.cpp DEPS ecv_common)
