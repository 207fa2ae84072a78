# SPDX-License-Identifier: MIT
# Report layers drawn over the left image: one library per branch (see layer.h).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/edge_layers.cpp)
  ecvgrasp_library(ecv_overlay_edges SOURCES edge_layers.cpp draw_util.cpp DEPS ecv_edges)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/texture_layers.cpp)
  ecvgrasp_library(ecv_overlay_texture SOURCES texture_layers.cpp draw_util.cpp DEPS ecv_texture)
endif()
