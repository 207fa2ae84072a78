add_library(ecv_testing STATIC test_paths.cpp)
target_include_directories(ecv_testing PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(ecv_testing PUBLIC
  ECVGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ECVGRASP_BINARY="$<TARGET_FILE:ecvgrasp>")
target_link_libraries(ecv_testing PUBLIC GTest::gtest)


# Guards the rule of ecvgrasp_test: a test that skips itself fails (see tests/CMakeLists.txt).
ecvgrasp_test(skip_guard_test SOURCES skip_guard_test.cpp EXPECT_FAILURE)
