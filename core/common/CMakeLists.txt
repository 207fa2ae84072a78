ecvgrasp_library(ecv_common SOURCES errors.cpp options.cpp
                 DEPS fmt::fmt nlohmann_json::nlohmann_json)
