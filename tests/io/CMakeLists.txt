find_package(ZLIB REQUIRED)
ecvgrasp_test(io_test SOURCES io_test.cpp bounded_readers_test.cpp image_codecs_test.cpp DEPS ecv_io ZLIB::ZLIB)
