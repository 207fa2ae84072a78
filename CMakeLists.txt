# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.20)
project(ecvgrasp VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ECVGRASP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# libFuzzer targets of every reader (tests/fuzz, scripts/fuzz.sh): clang only; everything is
# compiled with coverage instrumentation and ASan + UBSan, the fuzz_<target> executables link
# libFuzzer's main.
option(ECVGRASP_FUZZ "Build the libFuzzer targets (clang; -fsanitize=fuzzer,address,undefined)" OFF)
option(ECVGRASP_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ECVGRASP_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)

if(ECVGRASP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(ECVGRASP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ECVGRASP_FUZZ needs clang (CXX=clang++-14 CC=clang-14)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
# The project's libraries link OpenCV without imgcodecs, which pulls in about 110 more shared
# libraries: core/io/image_codecs.h opens it at run time. Tests and benchmarks that call
# cv::imread or cv::imwrite themselves link it.
set(ECVGRASP_OPENCV_LIBS opencv_core opencv_imgproc opencv_calib3d)
find_package(PNG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(assimp REQUIRED)
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(Threads REQUIRED)
find_package(TIFF REQUIRED)
find_path(MUSTACHE_INCLUDE_DIR NAMES mustache.hpp PATH_SUFFIXES kainjow REQUIRED)

# The ecvgrasp executable's allocator (app/heap.h): gperftools' tcmalloc, whose per-thread caches
# take the stages' many small blocks without glibc's arena lock. Not in the sanitizer and fuzz
# builds, whose runtimes own malloc.
option(ECVGRASP_TCMALLOC "Link the ecvgrasp executable against tcmalloc_minimal" ON)
if(ECVGRASP_TCMALLOC AND NOT ECVGRASP_SANITIZE AND NOT ECVGRASP_FUZZ)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(TCMALLOC IMPORTED_TARGET libtcmalloc_minimal)
  if(NOT TCMALLOC_FOUND)
    message(FATAL_ERROR "tcmalloc_minimal not found: install libgoogle-perftools-dev "
                        "(scripts/install-deps.sh) or configure with -DECVGRASP_TCMALLOC=OFF")
  endif()
endif()

# Project code is compiled with warnings as errors; third-party headers are included as SYSTEM.
set(ECVGRASP_WARNINGS -Wall -Wextra -Werror)
if(ECVGRASP_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12's flow warnings (-Wmaybe-uninitialized, -Warray-bounds) misfire inside libstdc++
  # (<regex>, <algorithm>) under the sanitizers' instrumentation: there they stay warnings. The
  # plain build, which CI runs, keeps them errors.
  set(ECVGRASP_WARNINGS -Wall -Wextra)
endif()

# ecvgrasp_library(<name> SOURCES ... DEPS ...): one library per concept folder.
function(ecvgrasp_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${ECVGRASP_WARNINGS})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
endfunction()

add_subdirectory(core)
add_subdirectory(render)
add_subdirectory(app)

if(ECVGRASP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(ECVGRASP_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
