// SPDX-License-Identifier: MIT
// The geometric tests that select encompassing grasps (DESIGN section 6, after the paper and
// Ponce & Faverjon 1995), as small pure functions. Contact normals are the directions the
// fingers push (into the object); beta = atan(mu) is the friction cone's half angle.
// Degenerate input (zero-length normals, coincident contacts, collinear normals) never passes.
#pragma once

#include <Eigen/Core>
#include <array>

namespace ecvgrasp {

// Friction cone half angle (rad) of a Coulomb coefficient mu >= 0.
double FrictionHalfAngle(double mu);

// Pair, friction: the angle between the two normals is within pi +- beta (the normals are
// opposite up to the friction cone), and they point towards each other: each normal has a
// positive component towards the other contact.
bool PairNormalsOppose(const Eigen::Vector3d& p_a, const Eigen::Vector3d& n_a,
                       const Eigen::Vector3d& p_b, const Eigen::Vector3d& n_b, double beta);

// A contact region: the stretch of boundary a finger may touch, a segment through `point`
// along unit `axis`, half_length (m) to each side; `normal` as above.
struct ContactRegion {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  double half_length = 0;
};

// Region `from`, projected forward along its normal (swept into a half strip), meets region
// `onto`.
bool RegionProjectsOnto(const ContactRegion& from, const ContactRegion& onto);
// Pair, region overlap: at least one of the two projects onto the other.
bool RegionsOverlap(const ContactRegion& a, const ContactRegion& b);

// Triplet: the normals, projected onto the plane with unit normal `plane_normal`, positively
// span that plane (every vector of the plane is a non-negative combination of them; for three
// vectors: the origin is strictly inside the triangle of their tips).
bool PositivelySpanPlane(const std::array<Eigen::Vector3d, 3>& normals,
                         const Eigen::Vector3d& plane_normal);

// Triplet: the three friction cones (apex at the contact, axis the normal, half angle beta),
// in the plane with unit normal `plane_normal` (points and normals projected onto it), have a
// common point.
bool FrictionConesIntersect(const std::array<Eigen::Vector3d, 3>& points,
                            const std::array<Eigen::Vector3d, 3>& normals,
                            const Eigen::Vector3d& plane_normal, double beta);

}  // namespace ecvgrasp
