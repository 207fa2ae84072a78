# SPDX-License-Identifier: MIT
ecvgrasp_test(evaluation_test SOURCES statistics_test.cpp DEPS ecv_evaluation)
