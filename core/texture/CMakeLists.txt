# SPDX-License-Identifier: MIT
# ECV texture branch: texlets, seams, surflings, surfaces, boundary surflings, table plane.
# Depends on ecv_edges for the edge branch's data types (contours and 3D line segments, along
# which seams between touching objects are found); edges never depends on texture.
ecvgrasp_library(ecv_texture
  SOURCES texlet.cpp seams.cpp surfling.cpp surface.cpp table.cpp link_decisions.cpp surface_truth.cpp
          texture_branch.cpp
  DEPS ecv_edges ecv_stereo ecv_io ecv_geometry ${ECVGRASP_OPENCV_LIBS})
