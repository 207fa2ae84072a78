# SPDX-License-Identifier: MIT
# Embree stereo renderer (stereo_renderer.h): camera images and ground truth of a Scene.
# ecv_scene carries scene.h's dependencies once it exists; scene.h itself is header-only here.
set(ECV_RENDER_EMBREE_SCENE_DEP ecv_io)
if(TARGET ecv_scene)
  set(ECV_RENDER_EMBREE_SCENE_DEP ecv_scene ecv_io)
endif()
ecvgrasp_library(ecv_render_embree SOURCES stereo_renderer.cpp embree_handles.cpp
                 DEPS ${ECV_RENDER_EMBREE_SCENE_DEP} embree TBB::tbb)
