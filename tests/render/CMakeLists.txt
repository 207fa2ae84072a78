# SPDX-License-Identifier: MIT
# Scenes built in code (planes, boxes, cylinders, procedural textures, rigs): other test folders
# may link this to render their own ground-truth scenes.
add_library(ecv_render_test_scenes STATIC render_test_scenes.cpp)
target_compile_options(ecv_render_test_scenes PRIVATE ${ECVGRASP_WARNINGS})
target_link_libraries(ecv_render_test_scenes PUBLIC ecv_scene)

ecvgrasp_test(render_embree_test
              SOURCES stereo_renderer_test.cpp demo_scenes_test.cpp sampling_test.cpp
              DEPS ecv_render_embree ecv_render_test_scenes ecv_scene)

ecvgrasp_test(render_osmesa_test
              SOURCES inspection_renderer_test.cpp layers_3d_test.cpp gltf_export_test.cpp
                      hand_drawing_test.cpp grasp_drawing_test.cpp trial_animation_test.cpp
              DEPS ecv_render_osmesa ecv_render_embree ecv_render_test_scenes ecv_scene ecv_io
                   assimp::assimp)

# Recorded trial frames from core/sim drawn as animations (links Bullet through ecv_sim).
ecvgrasp_test(render_trial_test SOURCES trial_frames_test.cpp
              DEPS ecv_render_trial ecv_sim ecv_scene ecv_io)
