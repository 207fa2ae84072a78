# SPDX-License-Identifier: MIT
# Scene model, scene/object file loader and validator, shapes, meshes (assimp), textures.
ecvgrasp_library(ecv_scene
                 SOURCES scene_loader.cpp json_check.cpp shapes.cpp textures.cpp mesh_loader.cpp
                         scene_paths.cpp scene_warnings.cpp
                 DEPS ecv_io ecv_geometry assimp::assimp ${ECVGRASP_OPENCV_LIBS} fmt::fmt)
target_include_directories(ecv_scene SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
