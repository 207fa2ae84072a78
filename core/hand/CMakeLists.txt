# SPDX-License-Identifier: MIT
# The Schunk SDH-2: its numbers, forward/inverse kinematics, collision shapes.
ecvgrasp_library(ecv_hand SOURCES sdh2.cpp kinematics.cpp shapes.cpp hand_ik.cpp
                 DEPS ecv_geometry ecv_common Eigen3::Eigen)
