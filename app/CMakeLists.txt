# SPDX-License-Identifier: MIT
add_executable(ecvgrasp main.cpp)
target_compile_options(ecvgrasp PRIVATE ${ECVGRASP_WARNINGS})
target_link_libraries(ecvgrasp PRIVATE ecv_io CLI11::CLI11 spdlog::spdlog)
