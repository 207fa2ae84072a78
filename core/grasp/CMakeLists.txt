# SPDX-License-Identifier: MIT
# grasps.json on its own, so the simulator reads any planner's grasps without the vision
# stages; then the six EGAs, their hand poses and the pre-grasp collision check, and the
# baselines (dense-stereo antipodal sampler, random top-down grasps) through the same steps.
ecvgrasp_library(ecv_grasp_file SOURCES grasp_file.cpp
                 DEPS ecv_hand ecv_scene ecv_io nlohmann_json::nlohmann_json fmt::fmt)
ecvgrasp_library(ecv_grasp
                 SOURCES grasp.cpp predicates.cpp surface_contacts.cpp collision.cpp ega.cpp
                         point_cloud.cpp baseline.cpp antipodal.cpp top_down.cpp
                 DEPS ecv_grasp_file ecv_hand ecv_edges ecv_texture)
