// SPDX-License-Identifier: MIT
// The simulator's view of an object's shape: exact primitives where Bullet has them (boxes,
// cylinders), otherwise a union of convex pieces that follows the true geometry, and the mass
// properties of that solid. Computed once per scene (the read-only model) and turned into
// Bullet shapes per trial, so trials share nothing mutable.
//
// Convex pieces:
//  - a solid of revolution is cut into one frustum-like slab per profile segment (exact up to
//    the polygon of `round_segments` sides around the axis: the union of the slabs is the solid);
//  - an open vessel (cup) becomes its floor slab plus its wall cut into `round_segments`
//    wedges per profile segment, so a finger can go inside;
//  - a mesh becomes the convex hull of its vertices (a decomposition is a later refinement;
//    the scene library's meshes are close to convex).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <ostream>
#include <vector>

#include "core/scene/scene.h"

namespace ecvgrasp {

struct CollisionGeometryOptions {
  int round_segments = 32;    // polygon sides around revolution solids (cylinders are exact)
  double min_wall = 0.002;    // m: an open vessel's wall is at least this thick
  int max_hull_points = 128;  // a mesh hull keeps at most this many vertices (cost of GJK)
};

// Mass properties of a solid of uniform density, in the object frame.
struct MassProperties {
  double volume = 0;                                         // m^3
  Eigen::Vector3d centre_of_mass = Eigen::Vector3d::Zero();  // m, object frame
  // Principal axes: columns of `object_from_principal` (a rotation), moments per unit mass
  // (m^2) along them; Bullet wants a diagonal inertia in the body's own frame.
  Eigen::Matrix3d object_from_principal = Eigen::Matrix3d::Identity();
  Eigen::Vector3d unit_inertia = Eigen::Vector3d::Zero();  // m^2 (inertia / mass)
};

struct CollisionGeometry {
  enum class Kind { kBox, kCylinder, kConvexPieces };
  Kind kind = Kind::kBox;
  Eigen::Vector3d box_half_extents = Eigen::Vector3d::Zero();  // m (kBox)
  double radius = 0;                                           // m (kCylinder, axis z)
  double half_height = 0;                                      // m (kCylinder)
  // Vertices of each convex piece (kConvexPieces), object frame, m; each list is the vertex set
  // of its own hull (no interior points).
  std::vector<std::vector<Eigen::Vector3d>> pieces;
  MassProperties mass;
};
std::ostream& operator<<(std::ostream& os, const CollisionGeometry& g);

// Throws InputError(<object model file>, "shape", ...) for shapes it cannot represent (a flat
// mesh, a degenerate profile).
CollisionGeometry MakeCollisionGeometry(const SceneObject& object,
                                        const CollisionGeometryOptions& options = {});

// Volume, centre of mass and inertia of the convex hull of `points` (uniform density).
// Returns a zero volume for degenerate (flat) point sets.
struct HullMass {
  double volume = 0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second_moment = Eigen::Matrix3d::Zero();  // integral of x x^T dV about origin
};
HullMass ConvexHullMass(const std::vector<Eigen::Vector3d>& points);

// The vertices of the convex hull of `points` (order unspecified but deterministic).
std::vector<Eigen::Vector3d> ConvexHullVertices(const std::vector<Eigen::Vector3d>& points);

}  // namespace ecvgrasp
