# SPDX-License-Identifier: MIT
ecvgrasp_test(texture_test
  SOURCES texture_scenes.cpp texture_case.cpp texture_gt_test.cpp texture_invariants_test.cpp
  DEPS ecv_texture ecv_overlay_texture ecv_render_embree ecv_render_test_scenes ecv_scene)
