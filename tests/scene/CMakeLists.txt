# SPDX-License-Identifier: MIT
ecvgrasp_test(scene_test
              SOURCES shapes_test.cpp textures_test.cpp mesh_loader_test.cpp scene_loader_test.cpp
                      malformed_test.cpp resource_bounds_test.cpp
              DEPS ecv_scene)
