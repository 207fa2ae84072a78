# SPDX-License-Identifier: MIT
# Known failures (issue 13): requirements the texture branch does not meet yet, with the figures
# measured when they were registered (README.md, "Known limits"). Remove an entry when it passes.
ecvgrasp_test(texture_test
  SOURCES texture_scenes.cpp texture_case.cpp texture_gt_test.cpp texture_invariants_test.cpp
          seams_test.cpp link_decisions_test.cpp surface_truth_test.cpp
  DEPS ecv_texture ecv_edges ecv_overlay_texture ecv_render_embree ecv_render_test_scenes ecv_scene
  KNOWN_FAILURES
    # demo/single_standing face 3: its best surface holds 35% of its 74 texlets (70% needed);
    # demo/double_touching face 4 (the tea box's top): 68.5% of 127.
    TextureGroundTruth.EveryBoxFaceCoveredByOnePureSurface
    # "touching": a 129-texlet surface of table texlets at z = 0.44 m faces the camera instead
    # of lying in the table plane (the table nearer than the disparity search range, matched at
    # its end), so it is not is_table.
    TextureGroundTruth.TableSurfaceIsTableAndObjectSurfacesAreNot)
# One set of defaults from 0.6 to 3 m and 640x480 to 2048x1536 (issue 11, scenes/scale). Known
# failures as measured when registered (README.md, "Known limits"); "share": of a face's texlets
# in its best surface (90% needed).
ecvgrasp_test(scale_test
  SOURCES scale_test.cpp texture_scenes.cpp ../edges/edge_gt.cpp
  DEPS ecv_texture ecv_edges ecv_render_embree ecv_render_test_scenes ecv_scene
  KNOWN_FAILURES
    # Worst face shares: 0.6 m 58% (tea box side), 1.2 m 6%, 2 m 0%, 3 m 0% (640x480); 3 m
    # 2048x1536 0%. Texlet links inside the faces are mostly cut by the normal angle.
    Boxes/ScaleSuite.EveryBoxFaceIsOneSurface/boxes_0_6m_640x480
    Boxes/ScaleSuite.EveryBoxFaceIsOneSurface/boxes_1_2m_640x480
    Boxes/ScaleSuite.EveryBoxFaceIsOneSurface/boxes_2m_640x480
    Boxes/ScaleSuite.EveryBoxFaceIsOneSurface/boxes_3m_640x480
    Boxes/ScaleSuite.EveryBoxFaceIsOneSurface/boxes_3m_2048x1536
    # Table share: 16.6% (1.2 m), 2.7% (2 m), 2.2% (3 m) at 640x480; 80.4% at 3 m 2048x1536.
    Boxes/ScaleSuite.TableIsOneSurface/boxes_1_2m_640x480
    Boxes/ScaleSuite.TableIsOneSurface/boxes_2m_640x480
    Boxes/ScaleSuite.TableIsOneSurface/boxes_3m_640x480
    Boxes/ScaleSuite.TableIsOneSurface/boxes_3m_2048x1536
    # Median texlet depth error 26.2 mm = 0.87% of 3 m (640x480).
    Boxes/ScaleSuite.MedianTexletDepthErrorUnderHalfAPercent/boxes_3m_640x480
    # Median segment depth error 13.1 mm = 0.65% of 2 m, 49.4 mm = 1.65% of 3 m (640x480).
    Boxes/ScaleSuite.MedianSegmentDepthErrorUnderHalfAPercent/boxes_2m_640x480
    Boxes/ScaleSuite.MedianSegmentDepthErrorUnderHalfAPercent/boxes_3m_640x480
    # The board's best surface holds 40.4% of its 2031 texlets.
    ScaleBoard.BoardIsOneSurface)
