ecvgrasp_library(ecv_io SOURCES read_file.cpp json_file.cpp image_io.cpp calib_io.cpp stereo_frame.cpp output_dir.cpp
                 DEPS ecv_geometry nlohmann_json::nlohmann_json fmt::fmt ${OpenCV_LIBS} TIFF::TIFF)
target_include_directories(ecv_io SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
