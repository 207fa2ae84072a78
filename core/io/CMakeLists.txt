ecvgrasp_library(ecv_io SOURCES read_file.cpp json_file.cpp image_io.cpp image_codecs.cpp calib_io.cpp stereo_frame.cpp output_dir.cpp
                 DEPS ecv_geometry nlohmann_json::nlohmann_json fmt::fmt ${ECVGRASP_OPENCV_LIBS} TIFF::TIFF
                      PNG::PNG ${CMAKE_DL_LIBS})
# image_codecs.cpp opens OpenCV's imgcodecs at run time, by the soname it was built against.
set_source_files_properties(image_codecs.cpp PROPERTIES COMPILE_DEFINITIONS
                            "ECVGRASP_IMGCODECS_SONAME=\"$<TARGET_SONAME_FILE_NAME:opencv_imgcodecs>\"")
target_include_directories(ecv_io SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
