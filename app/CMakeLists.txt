# SPDX-License-Identifier: MIT
set(REPORT_ASSETS index.mustache scene.mustache style.css report.js table.js inspector.js)
set(REPORT_ASSET_PATHS)
foreach(a ${REPORT_ASSETS})
  list(APPEND REPORT_ASSET_PATHS ${PROJECT_SOURCE_DIR}/report_templates/${a})
endforeach()
set(EMBEDDED_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_files.cpp)
string(REPLACE ";" "\\;" REPORT_ASSETS_ARG "${REPORT_ASSETS}")
add_custom_command(
  OUTPUT ${EMBEDDED_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${EMBEDDED_CPP} -DINPUT_DIR=${PROJECT_SOURCE_DIR}/report_templates
          "-DFILES=${REPORT_ASSETS_ARG}" -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${REPORT_ASSET_PATHS} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding report templates")

ecvgrasp_library(ecv_app SOURCES bench_command.cpp bench_report.cpp commands.cpp compare.cpp pipeline.cpp report_writer.cpp stages/stages.cpp
                         stages/input.cpp stages/edges.cpp stages/texture.cpp stages/grasps.cpp stages/baselines.cpp stages/trials.cpp
                         ${EMBEDDED_CPP}
                 DEPS ecv_scene ecv_render_embree ecv_stereo ecv_edges ecv_texture ecv_overlay_gt
                      ecv_overlay_edges ecv_overlay_texture ecv_overlay_grasp ecv_grasp ecv_evaluation ecv_io ecv_sim
                      ecv_render_osmesa ecv_render_trial spdlog::spdlog fmt::fmt)
target_include_directories(ecv_app SYSTEM PRIVATE ${MUSTACHE_INCLUDE_DIR})
target_compile_definitions(ecv_app PRIVATE ECVGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(ecvgrasp main.cpp heap.cpp)
target_compile_options(ecvgrasp PRIVATE ${ECVGRASP_WARNINGS})
target_link_libraries(ecvgrasp PRIVATE ecv_app CLI11::CLI11 spdlog::spdlog)
if(TARGET PkgConfig::TCMALLOC)
  target_link_libraries(ecvgrasp PRIVATE PkgConfig::TCMALLOC)
  target_compile_definitions(ecvgrasp PRIVATE ECVGRASP_WITH_TCMALLOC)
endif()
