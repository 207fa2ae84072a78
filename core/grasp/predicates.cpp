// SPDX-License-Identifier: MIT
#include "core/grasp/predicates.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/common/units.h"

namespace ecvgrasp {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kTiny = 1e-12;

double Cross(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Orthonormal basis (u, v) of the plane with unit normal n.
void PlaneBasis(const Vector3d& n, Vector3d& u, Vector3d& v) {
  u = n.unitOrthogonal();
  v = n.cross(u);
}

Vector2d Rotate(const Vector2d& d, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * d.x() - s * d.y(), s * d.x() + c * d.y()};
}

}  // namespace

double FrictionHalfAngle(double mu) { return std::atan(std::max(mu, 0.0)); }

bool PairNormalsOppose(const Vector3d& p_a, const Vector3d& n_a, const Vector3d& p_b,
                       const Vector3d& n_b, double beta) {
  const double la = n_a.norm(), lb = n_b.norm();
  if (la < kTiny || lb < kTiny) return false;
  const Vector3d ab = p_b - p_a;
  if (ab.norm() < kTiny) return false;
  // Angle between the normals >= pi - beta  <=>  angle(n_a, -n_b) <= beta.
  const double cos_opposite = -n_a.dot(n_b) / (la * lb);
  if (cos_opposite < std::cos(beta) - 1e-12) return false;
  return n_a.dot(ab) > 0 && n_b.dot(-ab) > 0;
}

bool RegionProjectsOnto(const ContactRegion& from, const ContactRegion& onto) {
  const double ln = from.normal.norm(), la = from.axis.norm();
  if (ln < kTiny || la < kTiny) return false;
  const Vector3d n = from.normal / ln, t = from.axis / la;
  const Vector3d d = onto.point - from.point;
  const double forward = d.dot(n);
  if (forward <= 0) return false;  // projected along the normal only, not backwards
  const double lo = onto.axis.norm() > kTiny ? onto.axis.normalized().dot(t) : 0.0;
  const double spread = std::max(onto.half_length, 0.0) * std::abs(lo);
  return std::abs(d.dot(t)) <= std::max(from.half_length, 0.0) + spread;
}

bool RegionsOverlap(const ContactRegion& a, const ContactRegion& b) {
  return RegionProjectsOnto(a, b) || RegionProjectsOnto(b, a);
}

bool PositivelySpanPlane(const std::array<Vector3d, 3>& normals, const Vector3d& plane_normal) {
  if (plane_normal.norm() < kTiny) return false;
  Vector3d u, v;
  PlaneBasis(plane_normal.normalized(), u, v);
  std::array<Vector2d, 3> n;
  for (int i = 0; i < 3; ++i) {
    n[i] = {normals[i].dot(u), normals[i].dot(v)};
    if (n[i].norm() < 1e-9) return false;
    n[i].normalize();
  }
  // Origin strictly inside the triangle of the tips: the three consecutive cross products
  // share a strict sign (all angular gaps between consecutive normals below pi).
  const double c01 = Cross(n[0], n[1]), c12 = Cross(n[1], n[2]), c20 = Cross(n[2], n[0]);
  constexpr double eps = 1e-9;
  return (c01 > eps && c12 > eps && c20 > eps) || (c01 < -eps && c12 < -eps && c20 < -eps);
}

bool FrictionConesIntersect(const std::array<Vector3d, 3>& points,
                            const std::array<Vector3d, 3>& normals, const Vector3d& plane_normal,
                            double beta) {
  if (plane_normal.norm() < kTiny || !(beta >= 0 && beta < kPi / 2)) return false;
  Vector3d u, v;
  PlaneBasis(plane_normal.normalized(), u, v);
  std::array<Vector2d, 3> p, n;
  for (int i = 0; i < 3; ++i) {
    p[i] = {points[i].dot(u), points[i].dot(v)};
    n[i] = {normals[i].dot(u), normals[i].dot(v)};
    if (n[i].norm() < 1e-9) return false;
    n[i].normalize();
  }
  const double closest =
      std::min({(p[0] - p[1]).norm(), (p[1] - p[2]).norm(), (p[2] - p[0]).norm()});
  if (closest < 1e-9) return false;  // coincident contacts: degenerate
  // Scale of the configuration for tolerances.
  const double scale =
      std::max({(p[0] - p[1]).norm(), (p[1] - p[2]).norm(), (p[2] - p[0]).norm(), 1e-3});
  const double tol = 1e-9 * scale;
  const double cos_beta = std::cos(beta);
  auto in_cone = [&](int i, const Vector2d& x) {
    const Vector2d d = x - p[i];
    const double len = d.norm();
    return len <= tol || d.dot(n[i]) >= len * cos_beta - tol;
  };
  auto in_all = [&](const Vector2d& x) { return in_cone(0, x) && in_cone(1, x) && in_cone(2, x); };
  // The intersection of pointed cones, when not empty, has a vertex: an apex or a crossing of
  // two boundary rays of different cones. Try them all.
  for (int i = 0; i < 3; ++i) {
    if (in_all(p[i])) return true;
  }
  std::array<std::array<Vector2d, 2>, 3> edge;
  for (int i = 0; i < 3; ++i) edge[i] = {Rotate(n[i], beta), Rotate(n[i], -beta)};
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j) {
      for (const Vector2d& di : edge[i]) {
        for (const Vector2d& dj : edge[j]) {
          // p_i + s di = p_j + t dj
          const double den = Cross(di, dj);
          if (std::abs(den) < 1e-12) continue;
          const Vector2d w = p[j] - p[i];
          const double s = Cross(w, dj) / den, t = Cross(w, di) / den;
          if (s < -tol || t < -tol) continue;  // rays, not lines
          if (in_all(p[i] + s * di)) return true;
        }
      }
    }
  }
  return false;
}

}  // namespace ecvgrasp
