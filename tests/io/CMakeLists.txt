ecvgrasp_test(io_test SOURCES io_test.cpp DEPS ecv_io)
