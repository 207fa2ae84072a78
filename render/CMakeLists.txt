add_subdirectory(embree)
add_subdirectory(osmesa)
add_subdirectory(overlay)
