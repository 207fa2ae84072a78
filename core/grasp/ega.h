// SPDX-License-Identifier: MIT
// Grasp generation: the three edge EGAs from coplanar co-coloured contour pairs and the three
// surface EGAs from boundary surflings (DESIGN section 6), each turned into a hand pose and
// pre-shape by inverse kinematics, then checked against the visual representation.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/common/options.h"
#include "core/edges/contours.h"
#include "core/edges/matching.h"
#include "core/edges/relations.h"
#include "core/grasp/collision.h"
#include "core/grasp/grasp.h"
#include "core/grasp/surface_contacts.h"
#include "core/hand/hand_ik.h"
#include "core/hand/sdh2.h"
#include "core/texture/surface.h"
#include "core/texture/surfling.h"
#include "core/texture/table.h"
#include "core/texture/texlet.h"

namespace ecvgrasp {

struct GraspOptions {
  double mu = 0.5;  // Coulomb coefficient assumed at every contact; beta = atan(mu)
  // m: contacts farther apart cannot be spanned by the SDH-2 (two fingers with distal links
  // parallel to the approach, proximal joints opened to -60 deg: 57 + 2 x 75 - 2 x 7 mm pads).
  double max_span = 0.19;
  double min_span = 0.02;           // m: closer contacts are one place, not a grasp
  double pinch_half_width = 0.005;  // m: pinch contacts this far to each side of the edge
  bool edge_grasps = true;          // generate e2EGA1-3
  bool surface_grasps = true;       // generate s2EGA1, s3EGA1, s2EGA3
  bool check_collisions = true;     // discard pre-grasp collisions with the visual scene
  GraspIkOptions ik;
  SurfaceContactOptions contacts;
  CollisionOptions collision;

  template <class V>
  void Visit(V&& v) {
    v("mu", mu, "Coulomb friction coefficient of the friction-cone tests; in [0, 5]");
    v("max_span", max_span, "m: largest contact distance the hand spans; in (0, 0.5]");
    v("min_span", min_span, "m: smallest contact distance of a grasp; in [0, max_span)");
    v("pinch_half_width", pinch_half_width,
      "m: pinch contacts to each side of the edge; in [0, 0.05)");
    v("edge_grasps", edge_grasps, "generate the edge EGAs (e2EGA1-3)");
    v("surface_grasps", surface_grasps, "generate the surface EGAs (s2EGA1, s3EGA1, s2EGA3)");
    v("check_collisions", check_collisions, "discard grasps colliding with the visual scene");
    ik.Visit(v);
    contacts.Visit(v);
    collision.Visit(v);
  }
  void Check() const;  // throws InputError("--set", "grasps.<field>", ...)
};

// What grasp generation reads: the hierarchy in the left camera frame.
struct GraspInput {
  const std::vector<LineSegment3D>* segments = nullptr;
  const std::vector<Contour>* contours = nullptr;
  const std::vector<ContourPair>* contour_pairs = nullptr;
  const std::vector<Texlet>* texlets = nullptr;
  const std::vector<Surfling>* surflings = nullptr;
  const std::vector<Surface>* surfaces = nullptr;
  const TablePlane* table = nullptr;  // may be null or not found
};

// Every EGA of the input, in the left camera frame (set.frame = "camera"). Deterministic.
GraspSet GenerateGrasps(const GraspInput& input, const HandModel& hand,
                        const GraspOptions& options);

}  // namespace ecvgrasp
