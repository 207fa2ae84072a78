ecvgrasp_library(ecv_geometry SOURCES camera.cpp colour.cpp plane.cpp pose.cpp
                 DEPS ecv_common Eigen3::Eigen)
