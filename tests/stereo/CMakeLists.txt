# SPDX-License-Identifier: MIT
ecvgrasp_test(disparity_test SOURCES disparity_test.cpp DEPS ecv_stereo)
ecvgrasp_test(doffs_test SOURCES doffs_test.cpp
              DEPS ecv_edges ecv_texture ecv_render_embree ecv_scene)
