add_library(ecv_testing STATIC test_paths.cpp)
target_include_directories(ecv_testing PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(ecv_testing PUBLIC
  ECVGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ECVGRASP_BINARY="$<TARGET_FILE:ecvgrasp>")
target_link_libraries(ecv_testing PUBLIC GTest::gtest)

