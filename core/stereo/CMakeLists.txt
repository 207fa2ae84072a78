# SPDX-License-Identifier: MIT
# Rectification of real pairs (rectify.cpp) and dense disparity (disparity.cpp).
ecvgrasp_library(ecv_stereo SOURCES rectify.cpp disparity.cpp DEPS ecv_io ${ECVGRASP_OPENCV_LIBS})
