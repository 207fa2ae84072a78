# SPDX-License-Identifier: MIT
ecvgrasp_test(sim_physics_test SOURCES collision_geometry_test.cpp frames_test.cpp scene_physics_test.cpp
              DEPS ecv_sim)
ecvgrasp_test(sim_trial_test SOURCES scene_trials_test.cpp trial_test.cpp trial_runner_test.cpp
              DEPS ecv_sim)
ecvgrasp_test(sim_cli_test SOURCES trial_cli_test.cpp DEPS ecv_sim nlohmann_json::nlohmann_json)
add_dependencies(sim_cli_test ecvgrasp)
