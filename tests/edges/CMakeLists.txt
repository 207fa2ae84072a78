# SPDX-License-Identifier: MIT
# Known failures (issue 13): requirements the edge branch does not meet yet, with the figures
# measured when they were registered (README.md, "Known limits"). Remove an entry when it passes.
ecvgrasp_test(edges_test
  SOURCES primitives_test.cpp matching_test.cpp contours_test.cpp contour_bridges_test.cpp
          edge_scene_test.cpp rectify_test.cpp edge_demo_test.cpp edge_test_scene.cpp edge_gt.cpp
  DEPS ecv_edges ecv_overlay_edges ecv_render_embree ecv_scene
  KNOWN_FAILURES
    # Top edges 0 and 2: facing colours Delta E 27.6 (20 allowed), coplanarity 0.9 deg.
    DemoStanding.OppositeTopEdgesAreCoplanarAndCocoloured
    # The can's top rim: the best contour covers 25% of its 104 visible samples.
    DemoDoubleApart.CanRimIsCoveredByOneOfItsContours
    # Tea box top edges covered by one contour: 90 / 13 / 84 / 11%.
    DemoDoubleApart.TeaBoxTopEdgesAreCoveredByItsOwnContours
    # Tea box top edges 0 and 2: facing colours Delta E 67.1; edges 1 and 3: one contour covers both.
    DemoDoubleApart.TeaBoxOppositeTopEdgesAreCoplanarAndCocoloured
    # 192 contours: 8 on the saltbox, 15 on the tea box. Saltbox top edges: 70 / 14 / 0 / 54%.
    DemoDoubleTouching.SaltboxTopEdgesAreCoveredByItsOwnContours
    # Saltbox: top edge 2 has no contour, edges 1 and 3 49 deg apart; tea box edges 0 and 2:
    # Delta E 66.3.
    DemoDoubleTouching.SaltboxOppositeTopEdgesAreCoplanarAndCocoloured
    DemoDoubleTouching.TeaBoxOppositeTopEdgesAreCoplanarAndCocoloured)
# Link records of the edge branch (issue 14 item 6), apart from edges_test.
ecvgrasp_test(edge_links_test SOURCES edge_link_decisions_test.cpp
  DEPS ecv_edges ecv_render_embree ecv_scene)
