# SPDX-License-Identifier: MIT
include(GoogleTest)

# ecvgrasp_test(<name> SOURCES ... DEPS ...): one GoogleTest binary registered with CTest.
# Tests find the build's binaries and the source tree through these definitions.
function(ecvgrasp_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE ${ECVGRASP_WARNINGS})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} ecv_testing GTest::gtest GTest::gtest_main)
  # No test skips itself; gtest reports a throwing SetUpTestSuite as "SKIPPED", which CTest
  # would count as skipped, not failed. Matching a string gtest never prints keeps it a failure.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 600 SKIP_REGULAR_EXPRESSION "ecvgrasp-tests-never-skip")
endfunction()

add_subdirectory(testing)
foreach(dir common geometry io scene stereo edges texture hand grasp sim render app browser)
  add_subdirectory(${dir})
endforeach()
