# SPDX-License-Identifier: MIT
# Fuzz targets of every reader (fuzz_targets.h): seeded GoogleTest loops in every build, and
# libFuzzer executables fuzz_<target> with -DECVGRASP_FUZZ=ON (clang; scripts/fuzz.sh).
add_library(ecv_fuzz_targets STATIC fuzz_targets.cpp fuzz_mutator.cpp)
target_include_directories(ecv_fuzz_targets PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(ecv_fuzz_targets PRIVATE ${ECVGRASP_WARNINGS})
target_compile_definitions(ecv_fuzz_targets PRIVATE ECVGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(ecv_fuzz_targets PUBLIC ecv_scene ecv_io ecv_grasp_file ecv_sim opencv_imgcodecs)

ecvgrasp_test(fuzz_loop_test SOURCES fuzz_loop_test.cpp DEPS ecv_fuzz_targets)

add_executable(fuzz_seeds fuzz_seeds.cpp)
target_compile_options(fuzz_seeds PRIVATE ${ECVGRASP_WARNINGS})
target_link_libraries(fuzz_seeds PRIVATE ecv_fuzz_targets)

if(ECVGRASP_FUZZ)
  foreach(t scene mesh calibration image grasp_file trial_frames)
    add_executable(fuzz_${t} fuzz_main.cpp)
    target_compile_options(fuzz_${t} PRIVATE ${ECVGRASP_WARNINGS})
    target_compile_definitions(fuzz_${t} PRIVATE ECVGRASP_FUZZ_TARGET="${t}")
    target_link_libraries(fuzz_${t} PRIVATE ecv_fuzz_targets)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
