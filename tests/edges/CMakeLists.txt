# SPDX-License-Identifier: MIT
ecvgrasp_test(edges_test SOURCES primitives_test.cpp
              DEPS ecv_edges)
