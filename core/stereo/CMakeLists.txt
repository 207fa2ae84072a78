# SPDX-License-Identifier: MIT
# Rectification of real pairs (rectify.cpp) and dense disparity (disparity.cpp).
set(ECV_STEREO_SOURCES)
foreach(f rectify.cpp disparity.cpp)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
    list(APPEND ECV_STEREO_SOURCES ${f})
  endif()
endforeach()
if(ECV_STEREO_SOURCES)
  ecvgrasp_library(ecv_stereo SOURCES ${ECV_STEREO_SOURCES} DEPS ecv_io ${OpenCV_LIBS})
endif()
