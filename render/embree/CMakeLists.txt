# SPDX-License-Identifier: MIT
# Embree stereo renderer (stereo_renderer.h): camera images and ground truth of a Scene.
ecvgrasp_library(ecv_render_embree SOURCES stereo_renderer.cpp embree_handles.cpp
                 DEPS ecv_scene ecv_io embree TBB::tbb)
