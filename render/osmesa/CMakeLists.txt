# SPDX-License-Identifier: MIT
# OSMesa inspection renderer (inspection_renderer.h): 3D views of scenes, hierarchy layers,
# grasps and trials, headless (no display, no GPU). Uses libOSMesa only: it exports the whole
# OpenGL API itself, and mixing it with libGL's dispatch would bind the wrong implementation.
# It is opened at run time (gl_context.h: LoadOsMesa), not linked, so processes that never
# draw do not load LLVM; the library is still required at build time so a missing package
# shows here rather than at the first report.
find_library(OSMESA_LIBRARY NAMES OSMesa REQUIRED)
find_path(OSMESA_INCLUDE_DIR NAMES GL/osmesa.h REQUIRED)
ecvgrasp_library(ecv_render_osmesa
                 SOURCES gl_context.cpp draw_list.cpp views.cpp inspection_renderer.cpp
                         layers_3d.cpp gltf_export.cpp report_views.cpp hand_drawing.cpp
                         grasp_drawing.cpp trial_animation.cpp
                 DEPS ecv_scene ecv_geometry ecv_edges ecv_texture ecv_hand ecv_grasp ecv_overlay_util
                      ecv_overlay_grasp assimp::assimp
                      fmt::fmt
                      ${ECVGRASP_OPENCV_LIBS} ${CMAKE_DL_LIBS})
target_include_directories(ecv_render_osmesa SYSTEM PRIVATE ${OSMESA_INCLUDE_DIR})

# Recorded trial frames (core/sim) as animation poses: apart, so ecv_render_osmesa needs no Bullet.
ecvgrasp_library(ecv_render_trial SOURCES trial_frames.cpp DEPS ecv_render_osmesa ecv_sim)
