# SPDX-License-Identifier: MIT
if(TARGET ecv_stereo AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/../../core/stereo/disparity.cpp)
  ecvgrasp_test(disparity_test SOURCES disparity_test.cpp DEPS ecv_stereo)
endif()
