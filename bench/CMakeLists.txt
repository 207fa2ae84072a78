# SPDX-License-Identifier: MIT
# Benchmarks (Google Benchmark). Run e.g. build/bench/render_bench --benchmark_repetitions=5.
add_library(ecv_bench_support INTERFACE)
target_link_libraries(ecv_bench_support INTERFACE ecv_render_embree ecv_scene)
target_compile_definitions(ecv_bench_support INTERFACE ECVGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

foreach(b render_bench edges_bench texture_bench scene_bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${b}.cpp)
    add_executable(${b} ${b}.cpp)
    target_compile_options(${b} PRIVATE ${ECVGRASP_WARNINGS})
    target_link_libraries(${b} PRIVATE ecv_bench_support benchmark::benchmark)
  endif()
endforeach()

# The texture benchmark also runs the texture branch.
if(TARGET texture_bench)
  target_link_libraries(texture_bench PRIVATE ecv_texture)
endif()

# The edge benchmark also runs the edge branch.
if(TARGET edges_bench)
  target_link_libraries(edges_bench PRIVATE ecv_edges)
endif()
