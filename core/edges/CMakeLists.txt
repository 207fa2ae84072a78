# SPDX-License-Identifier: MIT
# ECV edge branch: 2D edge primitives, stereo matching, 3D line segments, contours, relations.
ecvgrasp_library(ecv_edges SOURCES primitives.cpp matching.cpp contours.cpp contour_bridges.cpp relations.cpp
                         edge_branch.cpp edge_link_decisions.cpp
                 DEPS ecv_stereo ecv_io ecv_geometry ${ECVGRASP_OPENCV_LIBS} Threads::Threads)
