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
