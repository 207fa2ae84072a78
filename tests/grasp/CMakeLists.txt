# SPDX-License-Identifier: MIT
ecvgrasp_test(grasp_file_test SOURCES grasp_file_test.cpp DEPS ecv_grasp_file)
ecvgrasp_test(grasp_test SOURCES predicates_test.cpp ega_test.cpp collision_test.cpp baselines_test.cpp
              DEPS ecv_grasp)
ecvgrasp_test(grasp_demo_test SOURCES grasp_demo_test.cpp
              DEPS ecv_grasp ecv_render_embree ecv_scene)
