# SPDX-License-Identifier: MIT
# Bullet grasp trials (issue 8): scene physics, the SDH-2 as a multibody, the trial protocol,
# recorded frames. Built against Bullet's double-precision libraries (bullet-float64.pc);
# Bullet headers stay inside core/sim's sources and internal headers.
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET64 REQUIRED IMPORTED_TARGET bullet-float64)
ecvgrasp_library(ecv_sim
                 SOURCES bullet_world.cpp collision_geometry.cpp frames.cpp hand_body.cpp
                         scene_physics.cpp sim_options.cpp scene_trials.cpp trial.cpp trial_grasps.cpp trial_io.cpp
                         trial_runner.cpp
                 DEPS ecv_scene ecv_hand ecv_grasp_file ecv_common PkgConfig::BULLET64 nlohmann_json::nlohmann_json
                      fmt::fmt Threads::Threads)
