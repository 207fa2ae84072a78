ecvgrasp_test(cli_test SOURCES cli_test.cpp DEPS ecv_io ecv_grasp_file nlohmann_json::nlohmann_json)
add_dependencies(cli_test ecvgrasp)
