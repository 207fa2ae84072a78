# SPDX-License-Identifier: MIT
ecvgrasp_test(hand_test SOURCES sdh2_test.cpp hand_ik_test.cpp DEPS ecv_hand)
