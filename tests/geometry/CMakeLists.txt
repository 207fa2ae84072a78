ecvgrasp_test(geometry_test SOURCES geometry_test.cpp DEPS ecv_geometry)
