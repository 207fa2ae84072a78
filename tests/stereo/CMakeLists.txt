# SPDX-License-Identifier: MIT
ecvgrasp_test(disparity_test SOURCES disparity_test.cpp DEPS ecv_stereo)
