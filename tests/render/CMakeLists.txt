# SPDX-License-Identifier: MIT
ecvgrasp_test(render_embree_test
              SOURCES stereo_renderer_test.cpp demo_scenes_test.cpp sampling_test.cpp
                      render_test_scenes.cpp
              DEPS ecv_render_embree ecv_scene)
