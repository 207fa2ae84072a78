# SPDX-License-Identifier: MIT
# ECV texture branch: texlets, surflings, surfaces, boundary surflings, table plane.
ecvgrasp_library(ecv_texture
  SOURCES texlet.cpp surfling.cpp surface.cpp table.cpp texture_branch.cpp
  DEPS ecv_stereo ecv_io ecv_geometry ${OpenCV_LIBS})
