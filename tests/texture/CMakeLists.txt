# SPDX-License-Identifier: MIT
if(TARGET ecv_render_embree AND TARGET ecv_overlay_texture AND TARGET ecv_scene)
  ecvgrasp_test(texture_test
    SOURCES texture_scenes.cpp texture_case.cpp texture_gt_test.cpp texture_invariants_test.cpp
    DEPS ecv_texture ecv_overlay_texture ecv_render_embree ecv_scene)
endif()
