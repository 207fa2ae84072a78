# SPDX-License-Identifier: MIT
ecvgrasp_test(evaluation_test SOURCES statistics_test.cpp DEPS ecv_evaluation)
ecvgrasp_test(bench_scenes_test SOURCES bench_scenes_test.cpp DEPS ecv_sim ecv_scene)
# The committed suite is exactly what its generator writes.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME bench_scenes.GeneratorRewritesTheCommittedSuite
         COMMAND sh -c "rm -rf \"$1\" && \"$0\" \"$2/make_bench.py\" --out \"$1\" >/dev/null && diff -r -x make_bench.py -x __pycache__ -x README.md \"$2\" \"$1\""
                 ${Python3_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/bench_regenerated
                 ${PROJECT_SOURCE_DIR}/scenes/bench)
