# SPDX-License-Identifier: MIT
include(GoogleTest)

# ecvgrasp_test(<name> SOURCES ... DEPS ... [KNOWN_FAILURES Suite.Test ...] [EXPECT_FAILURE]):
# one GoogleTest binary registered with CTest. Tests find the build's binaries and the source tree through
# these definitions.
#
# No test skips itself, and none may pass as skipped: gtest exits 0 after a GTEST_SKIP and
# reports the tests of a suite whose SetUpTestSuite threw as "SKIPPED". So "[  SKIPPED ]" in
# the output fails the test. gtest_discover_tests also gives every test the skip expression
# "[  SKIPPED ]", which CTest applies first (a match is "Skipped" whatever the exit code or
# other expressions say) and which no later property removes (CTest accumulates expressions),
# so CTest reads the discovered tests through a copy of the list without it (the include file
# written below).
#
# KNOWN_FAILURES: tests that state a requirement the code does not meet yet (issue 13). Each
# is left out of discovery and registered on its own as known_failure.<Suite.Test> with
# WILL_FAIL, so it shows in every run and turns red the day it starts to pass (remove it from
# the list then) or when the filter no longer names a test (gtest runs nothing and exits 0).
# Each entry carries the measured figure in a comment and in README.md's "Known limits".
#
# EXPECT_FAILURE: every test of the binary must fail under these rules (WILL_FAIL on top of
# them); only for tests/testing's guard that a GTEST_SKIP counts as a failure.
function(ecvgrasp_test name)
  cmake_parse_arguments(ARG "EXPECT_FAILURE" "" "SOURCES;DEPS;KNOWN_FAILURES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE ${ECVGRASP_WARNINGS})
  # opencv_imgcodecs: tests read and write images with cv::imread / cv::imwrite directly.
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} ecv_testing opencv_imgcodecs GTest::gtest
                                        GTest::gtest_main)
  set(filter_args "")
  if(ARG_KNOWN_FAILURES)
    list(JOIN ARG_KNOWN_FAILURES ":" excluded)
    set(filter_args TEST_FILTER "-${excluded}")
  endif()
  set(expect_failure "")
  if(ARG_EXPECT_FAILURE)
    set(expect_failure WILL_FAIL TRUE)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 ${filter_args}
                       PROPERTIES TIMEOUT 600 FAIL_REGULAR_EXPRESSION "\\[  SKIPPED \\]"
                                  ${expect_failure})
  # Replace the include file gtest_discover_tests just registered with one that strips the skip
  # expression from the discovered list (and fails loudly if it no longer finds it).
  get_property(includes DIRECTORY PROPERTY TEST_INCLUDE_FILES)
  list(POP_BACK includes gtest_include)
  string(REPLACE "_include.cmake" "_tests.cmake" discovered "${gtest_include}")
  set(stripped "${CMAKE_CURRENT_BINARY_DIR}/${name}_tests_no_skip.cmake")
  set(no_skip_include "${CMAKE_CURRENT_BINARY_DIR}/${name}_include_no_skip.cmake")
  file(CONFIGURE OUTPUT "${no_skip_include}" @ONLY CONTENT [===[
if(EXISTS "@discovered@")
  file(READ "@discovered@" content)
  string(REPLACE "SKIP_REGULAR_EXPRESSION [==[\\[  SKIPPED \\]]==]" "" stripped "${content}")
  if(stripped STREQUAL content)
    message(FATAL_ERROR "@discovered@: gtest's skip expression not found (see tests/CMakeLists.txt)")
  endif()
  file(WRITE "@stripped@" "${stripped}")
  include("@stripped@")
else()
  include("@gtest_include@")
endif()
]===])
  list(APPEND includes "${no_skip_include}")
  set_property(DIRECTORY PROPERTY TEST_INCLUDE_FILES ${includes})
  foreach(test ${ARG_KNOWN_FAILURES})
    add_test(NAME known_failure.${test} COMMAND ${name} --gtest_filter=${test})
    set_tests_properties(known_failure.${test} PROPERTIES WILL_FAIL TRUE TIMEOUT 600
                                                          LABELS known_failure)
  endforeach()
endfunction()

add_subdirectory(testing)
foreach(dir common geometry io scene stereo edges texture hand grasp sim evaluation render app
    browser fuzz)
  add_subdirectory(${dir})
endforeach()
