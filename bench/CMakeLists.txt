# SPDX-License-Identifier: MIT
# Benchmarks (Google Benchmark), e.g. build/bench/render_bench --benchmark_repetitions=5.
# Figures are reported in issue notes; nothing here is asserted by a test.
add_library(ecv_bench_support INTERFACE)
target_link_libraries(ecv_bench_support INTERFACE ecv_render_embree ecv_scene opencv_imgcodecs)
target_compile_definitions(ecv_bench_support INTERFACE ECVGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# ecvgrasp_bench(<name> [DEPS ...]): <name>.cpp against the scene loader and the renderer.
function(ecvgrasp_bench name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE ${ECVGRASP_WARNINGS})
  target_link_libraries(${name} PRIVATE ecv_bench_support benchmark::benchmark ${ARG_DEPS})
endfunction()

ecvgrasp_bench(render_bench)
ecvgrasp_bench(scene_bench)
ecvgrasp_bench(edges_bench DEPS ecv_edges)      # edge branch vs StereoSGBM, same pair, same run
ecvgrasp_bench(texture_bench DEPS ecv_texture)  # texture branch vs StereoSGBM, same run
ecvgrasp_bench(grasp_bench DEPS ecv_grasp)    # grasp generation per demo scene
ecvgrasp_bench(sim_bench DEPS ecv_sim)          # grasp trials per second, 1 and 2 jobs
ecvgrasp_bench(inspection_bench DEPS ecv_render_osmesa)  # one OSMesa 3D view

# The reference process of analyze_vs_sgbm.sh (issue 11): OpenCV StereoSGBM with analyze's
# matcher and disparity range, reprojection, a binary PLY. A plain program, not a Google Benchmark.
add_executable(sgbm_to_ply sgbm_to_ply.cpp)
target_compile_options(sgbm_to_ply PRIVATE ${ECVGRASP_WARNINGS})
target_link_libraries(sgbm_to_ply PRIVATE ecv_stereo opencv_imgcodecs)
