# SPDX-License-Identifier: MIT
# Dependencies point one way: common <- geometry <- io <- scene <- stereo <- edges <- texture
# (edges and texture are sibling branches; texture uses the edge branch's contours and segments
# to find seams between touching objects, one way only: edges never uses texture); hand depends
# only on geometry; grasp on hand, edges, texture (its file type alone on hand and scene); sim
# on scene, hand and the grasp file type. evaluation (the benchmark statistics) on sim.
add_subdirectory(common)
add_subdirectory(geometry)
add_subdirectory(io)
add_subdirectory(scene)
add_subdirectory(stereo)
add_subdirectory(edges)
add_subdirectory(texture)
add_subdirectory(hand)
add_subdirectory(grasp)
add_subdirectory(sim)
add_subdirectory(evaluation)
