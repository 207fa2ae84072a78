# SPDX-License-Identifier: MIT
# Known failures (issue 13): requirements the edge branch does not meet yet, with the figures
# measured when they were registered (README.md, "Known limits"). Remove an entry when it passes.
ecvgrasp_test(edges_test
  SOURCES primitives_test.cpp matching_test.cpp contours_test.cpp edge_scene_test.cpp
          rectify_test.cpp edge_demo_test.cpp edge_test_scene.cpp edge_gt.cpp
  DEPS ecv_edges ecv_overlay_edges ecv_render_embree ecv_scene
  KNOWN_FAILURES
    # Top edges covered by one contour: 80 / 62 / 28 / 62% (70% needed).
    DemoStanding.TopEdgesOfTheBoxAreCoveredByContours
    # Top edges 0 and 2: facing colours Delta E 25.5 (20 allowed), coplanarity 2.4 deg.
    DemoStanding.OppositeTopEdgesAreCoplanarAndCocoloured
    # Top edges covered by one contour: 78 / 22 / 39 / 0%.
    DemoLying.TopEdgesOfTheBoxAreCoveredByContours
    # Top edge 3 has no contour at all (edges 0 and 2: 0.5 deg, Delta E 1.0, a seed).
    DemoLying.OppositeTopEdgesAreCoplanarAndCocoloured
    # The can's top rim: the best contour covers 24% of its 104 visible samples.
    DemoDoubleApart.CanRimIsCoveredByOneOfItsContours
    # Tea box top edges covered by one contour: 79 / 7 / 35 / 44%.
    DemoDoubleApart.TeaBoxTopEdgesAreCoveredByItsOwnContours
    # Tea box opposite top edges: facing colours Delta E 67.3 and 69.6 (coplanarity 3.1, 0.9 deg).
    DemoDoubleApart.TeaBoxOppositeTopEdgesAreCoplanarAndCocoloured
    # 92 contours: 3 on the saltbox, 1 on the tea box. Saltbox top edges: 0 / 42 / 0 / 0%.
    DemoDoubleTouching.SaltboxTopEdgesAreCoveredByItsOwnContours
    # Tea box top edges (3 visible): 0 / 0 / 0%.
    DemoDoubleTouching.TeaBoxTopEdgesAreCoveredByItsOwnContours
    # No two distinct covering contours for either pair of opposite top edges.
    DemoDoubleTouching.SaltboxOppositeTopEdgesAreCoplanarAndCocoloured
    DemoDoubleTouching.TeaBoxOppositeTopEdgesAreCoplanarAndCocoloured
    # 1 seed pair of 1,385 (on the saltbox); the tea box has none.
    DemoDoubleTouching.EveryBoxHasASeedPairOfItsOwnContours)
# Link records of the edge branch (issue 14 item 6), apart from edges_test.
ecvgrasp_test(edge_links_test SOURCES edge_link_decisions_test.cpp
  DEPS ecv_edges ecv_render_embree ecv_scene)
