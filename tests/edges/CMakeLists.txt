# SPDX-License-Identifier: MIT
ecvgrasp_test(edges_test SOURCES primitives_test.cpp matching_test.cpp edge_scene_test.cpp rectify_test.cpp
                      edge_demo_test.cpp edge_test_scene.cpp edge_gt.cpp
              DEPS ecv_edges ecv_overlay_edges ecv_render_embree ecv_scene)
