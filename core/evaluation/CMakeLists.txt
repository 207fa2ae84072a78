# SPDX-License-Identifier: MIT
# The benchmark (issue 10, DESIGN section 9): statistics over trial outcomes, summary.json.
ecvgrasp_library(ecv_evaluation SOURCES statistics.cpp
                 DEPS ecv_sim ecv_common nlohmann_json::nlohmann_json fmt::fmt)
