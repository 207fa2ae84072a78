add_subdirectory(embree)
add_subdirectory(overlay)
