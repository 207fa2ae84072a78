# SPDX-License-Identifier: MIT
# Known failures (issue 13): requirements the texture branch does not meet yet, with the figures
# measured when they were registered (README.md, "Known limits"). Remove an entry when it passes.
ecvgrasp_test(texture_test
  SOURCES texture_scenes.cpp texture_case.cpp texture_gt_test.cpp texture_invariants_test.cpp
          seams_test.cpp link_decisions_test.cpp surface_truth_test.cpp texlet_test.cpp
  DEPS ecv_texture ecv_edges ecv_overlay_texture ecv_render_embree ecv_render_test_scenes ecv_scene
  KNOWN_FAILURES
    # demo/single_standing face 3: its best surface holds 37.8% of its 74 texlets (70% needed);
    # (demo/double_touching face 4, the tea box's top: 75.6% of 127 since the texlet links'
    # noise allowance, 68.5% before).
    TextureGroundTruth.EveryBoxFaceCoveredByOnePureSurface
    # The same face, away from the light and seen at 66 deg: texlets cover 68% of its pixels,
    # the two largest of its 4 surfaces 30.6% (60% needed); texlets in no surfling (multi-coloured
    # print: colour pools under 3 texlets) make most of the rest.
    TextureGroundTruth.ShadowedFaceOfTheStandingSaltboxIsCoveredByAtMostTwoSurfaces)
# One set of defaults from 0.6 to 3 m and 640x480 to 2048x1536 (issue 11, scenes/scale). Known
# failures as measured when registered (README.md, "Known limits"); "share": of a face's texlets
# in its best surface (90% needed).
ecvgrasp_test(scale_test
  SOURCES scale_test.cpp texture_scenes.cpp ../edges/edge_gt.cpp
  DEPS ecv_texture ecv_edges ecv_render_embree ecv_render_test_scenes ecv_scene
  KNOWN_FAILURES
    # Worst face shares with the adaptive normal support (before it; before the texlet links'
    # noise allowance): 0.6 m 5% (15%; 0%; the large faces 72-90%, 72-86%, 58-81%), 1.2 m 25%
    # (15.6%; 5.7%; its large faces 31-79%, 16-30%), 2 m 0% (0%), 3 m 20% (0%) at 640x480; 3 m
    # 2048x1536 0% (23.1%; 0%), faces of 12-13 texlets. Texlets in no surfling (pools under 3)
    # and colour pools split by print make most of the rest.
    Boxes/ScaleSuite.EveryBoxFaceIsOneSurface/boxes_0_6m_640x480
    Boxes/ScaleSuite.EveryBoxFaceIsOneSurface/boxes_1_2m_640x480
    Boxes/ScaleSuite.EveryBoxFaceIsOneSurface/boxes_2m_640x480
    Boxes/ScaleSuite.EveryBoxFaceIsOneSurface/boxes_3m_640x480
    Boxes/ScaleSuite.EveryBoxFaceIsOneSurface/boxes_3m_2048x1536
    # Table share at 640x480: 76.8% (2 m), 6.5% (3 m) with widened texlets' positions from their
    # wider plane; 19.4%, 9.5% with the adaptive normal support alone; 5.4%, 4.3% before it;
    # 2.7%, 2.2% before the noise allowance (1.2 m: 16.6% -> 96.5% -> 98.8% -> 99.0%; 3 m
    # 2048x1536: 80.4% -> 94.9% -> 95.6%, both pass). Far away, SGBM's sub-pixel
    # disparities lock to whole pixels (a third within 1/32 px of one at 3 m): the texlet
    # normals' errors are that bias, correlated over the wider support (43.6 deg median at 3 m).
    Boxes/ScaleSuite.TableIsOneSurface/boxes_2m_640x480
    Boxes/ScaleSuite.TableIsOneSurface/boxes_3m_640x480
    # Median texlet depth error 22.5 mm = 0.75% of 3 m (640x480; 26.2 mm = 0.87% before widened
    # texlets took their position from their wider plane).
    Boxes/ScaleSuite.MedianTexletDepthErrorUnderHalfAPercent/boxes_3m_640x480
    # Median segment depth error 30.6 mm = 1.02% of 3 m (640x480; 1.46% before the support test's
    # gradient fell with depth, matching.support_slope; 1.65% before primitives were placed on
    # their fitted line, 1.53% before matching.min_support 2 -> 3). Most segments are on the
    # table's wood, whose 8 mm rings are 1.5 px apart there, and most of those join no contour:
    # the 90 segments on contours have a median of 10.3 mm. 2 m passes: 0.65 -> 0.53 -> 0.47 ->
    # 0.33%.
    Boxes/ScaleSuite.MedianSegmentDepthErrorUnderHalfAPercent/boxes_3m_640x480
    # The board's best surface holds 73.4% of its 2031 texlets (66.2% before widened texlets'
    # positions, 51.6% before the adaptive normal support, 40.4% before the allowance; surfaces.noise_sigmas = 2 gives 77.6%, 94.6%
    # before, but joins box faces with the table).
    ScaleBoard.BoardIsOneSurface)
