# SPDX-License-Identifier: MIT
# Dependencies point one way: common <- geometry <- io <- scene <- stereo <- edges, texture;
# hand depends only on geometry; sim on scene (and hand, grasp file types).
add_subdirectory(common)
add_subdirectory(geometry)
add_subdirectory(io)
add_subdirectory(scene)
add_subdirectory(stereo)
add_subdirectory(edges)
add_subdirectory(texture)
add_subdirectory(hand)
add_subdirectory(sim)
