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
    # Top edges covered by one contour: 78 / 22 / 39 / 10%.
    DemoLying.TopEdgesOfTheBoxAreCoveredByContours
    # Top edges 1 and 3: coplanarity 21.2 deg (edges 0 and 2: 0.5 deg, Delta E 1.0, a seed).
    DemoLying.OppositeTopEdgesAreCoplanarAndCocoloured
    # The can's top rim: the best contour covers 24% of its 104 visible samples.
    DemoDoubleApart.CanRimIsCoveredByOneOfItsContours
    # Tea box top edges covered by one contour: 90 / 7 / 39 / 44%.
    DemoDoubleApart.TeaBoxTopEdgesAreCoveredByItsOwnContours
    # Tea box top edges 1 and 3: facing colours Delta E 68.9 (edges 0 and 2: 1.1 deg, Delta E 1.0).
    DemoDoubleApart.TeaBoxOppositeTopEdgesAreCoplanarAndCocoloured
    # 106 contours: 6 on the saltbox, 12 on the tea box. Saltbox top edges: 56 / 42 / 0 / 0%.
    DemoDoubleTouching.SaltboxTopEdgesAreCoveredByItsOwnContours
    # Tea box top edges (3 visible): 53 / 2 / 45%.
    DemoDoubleTouching.TeaBoxTopEdgesAreCoveredByItsOwnContours
    # Saltbox: top edges 2 and 3 have no contour; tea box edges 0 and 2: Delta E 66.6.
    DemoDoubleTouching.SaltboxOppositeTopEdgesAreCoplanarAndCocoloured
    DemoDoubleTouching.TeaBoxOppositeTopEdgesAreCoplanarAndCocoloured)
# Link records of the edge branch (issue 14 item 6), apart from edges_test.
ecvgrasp_test(edge_links_test SOURCES edge_link_decisions_test.cpp
  DEPS ecv_edges ecv_render_embree ecv_scene)
