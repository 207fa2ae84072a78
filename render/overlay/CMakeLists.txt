# SPDX-License-Identifier: MIT
# Report layers drawn over the left image: one library per branch (see layer.h).
ecvgrasp_library(ecv_overlay_util SOURCES draw_util.cpp DEPS ecv_geometry ${ECVGRASP_OPENCV_LIBS})
ecvgrasp_library(ecv_overlay_gt SOURCES gt_layers.cpp DEPS ecv_overlay_util ecv_io)
ecvgrasp_library(ecv_overlay_edges SOURCES edge_layers.cpp DEPS ecv_overlay_util ecv_edges)
ecvgrasp_library(ecv_overlay_texture SOURCES texture_layers.cpp DEPS ecv_overlay_util ecv_texture)
ecvgrasp_library(ecv_overlay_grasp SOURCES grasp_layers.cpp DEPS ecv_overlay_util ecv_grasp ecv_io)
