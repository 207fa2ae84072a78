// SPDX-License-Identifier: MIT
#include "core/grasp/surface_contacts.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>

#include "core/common/errors.h"
#include "core/common/units.h"
#include "core/geometry/plane.h"

namespace ecvgrasp {
namespace {

using Eigen::Vector3d;

Vector3d ProjectPoint(const Vector3d& p, const Vector3d& o, const Vector3d& n) {
  return p - (p - o).dot(n) * n;
}

// Half the extent of the surfling's length x width rectangle along unit `axis`.
double HalfExtentAlong(const Surfling& s, const Vector3d& axis) {
  return 0.5 * (s.length * std::abs(s.major_axis.dot(axis)) +
                s.width * std::abs(s.minor_axis().dot(axis)));
}

// Whether another surfling of the surface lies beyond `s` against its outward direction
// (within its footprint along the boundary): if none, `s` is a strip one surfling wide.
bool HasInnerNeighbour(const Surfling& s, const Vector3d& inward, const Vector3d& axis,
                       const Surface& surface, const std::vector<Surfling>& surflings) {
  const double across = HalfExtentAlong(s, inward), along = HalfExtentAlong(s, axis);
  for (SurflingId id : surface.surflings) {
    if (id == s.id) continue;
    const Vector3d d = surflings[id.value].centre - s.centre;
    const double in = d.dot(inward);
    if (in > 0.5 * across && in < 4 * across + 0.01 && std::abs(d.dot(axis)) < along + 0.005) {
      return true;
    }
  }
  return false;
}

// Normals perpendicular to the boundary line through each contact and its like-facing
// neighbours (see SurfaceContactOptions::refine_normals); computed from the original normals
// for every contact before any is changed, so the result does not depend on the order.
void RefineNormals(const Vector3d& plane_normal, double radius,
                   std::vector<SurfaceContact>& contacts) {
  const double cos_agree = std::cos(35.0 * kDegToRad);
  std::vector<SurfaceContact> refined = contacts;
  for (size_t i = 0; i < contacts.size(); ++i) {
    std::vector<Vector3d> pts = {contacts[i].point};
    for (size_t j = 0; j < contacts.size(); ++j) {
      if (j == i || contacts[j].normal.dot(contacts[i].normal) < cos_agree) continue;
      if ((contacts[j].point - contacts[i].point).norm() > radius) continue;
      pts.push_back(contacts[j].point);
    }
    if (pts.size() < 2) continue;
    Vector3d mean = Vector3d::Zero();
    for (const Vector3d& p : pts) mean += p;
    mean /= static_cast<double>(pts.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const Vector3d& p : pts) {
      const Vector3d d = (p - mean) - (p - mean).dot(plane_normal) * plane_normal;
      cov += d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
    const Vector3d tangent = es.eigenvectors().col(2);
    Vector3d normal = plane_normal.cross(tangent);
    if (normal.norm() < 1e-9) continue;
    normal.normalize();
    if (normal.dot(contacts[i].normal) < 0) normal = -normal;
    // Only a correction: a boundary line at more than 35 deg from the surfling's own direction
    // means the neighbours lie around a bend, not along a side.
    if (normal.dot(contacts[i].normal) < cos_agree) continue;
    refined[i].normal = normal;
    refined[i].axis = plane_normal.cross(-normal).normalized();
    refined[i].half_length = contacts[i].half_length;
  }
  contacts = refined;
}

}  // namespace

void SurfaceContactOptions::Check(const char* stage) const {
  if (!(refine_radius > 0 && refine_radius <= 0.2)) {
    throw InputError("--set", std::string(stage) + ".refine_radius", "must be in (0, 0.2] m");
  }
}

SurfaceContacts ExtractSurfaceContacts(const Surface& surface,
                                       const std::vector<Surfling>& surflings,
                                       const SurfaceContactOptions& options) {
  SurfaceContacts out;
  out.surface = surface.id;
  for (SurflingId id : surface.surflings) {
    out.area += surflings[id.value].length * surflings[id.value].width;
  }
  std::vector<Vector3d> centres;
  for (SurflingId id : surface.boundary_surflings) centres.push_back(surflings[id.value].centre);
  const PlaneFit fit = FitPlane(centres);
  if (fit.valid) {
    out.plane_point = fit.centroid;
    out.plane_normal = fit.normal.dot(surface.normal) < 0 ? Vector3d(-fit.normal) : fit.normal;
  } else {
    out.plane_point = surface.centroid;
    out.plane_normal = surface.normal;
  }
  const Vector3d& o = out.plane_point;
  const Vector3d& n = out.plane_normal;
  for (SurflingId id : surface.boundary_surflings) {
    const Surfling& s = surflings[id.value];
    if (s.on_table || (options.skip_corners && s.corner)) continue;
    Vector3d outward = s.boundary_direction - s.boundary_direction.dot(n) * n;
    if (outward.norm() < 1e-9) continue;  // direction along the plane normal: no contact
    outward.normalize();
    SurfaceContact c;
    c.surfling = id;
    c.point = ProjectPoint(s.boundary_point, o, n);
    c.normal = -outward;
    c.axis = n.cross(outward).normalized();
    c.half_length = HalfExtentAlong(s, c.axis);
    c.confidence = s.confidence;
    out.contacts.push_back(c);
    if (options.strips && !HasInnerNeighbour(s, -outward, c.axis, surface, surflings)) {
      // The far side: the outer edge mirrored through the centre along the direction.
      const Vector3d centre = ProjectPoint(s.centre, o, n);
      SurfaceContact far = c;
      far.point = c.point - 2 * (c.point - centre).dot(outward) * outward;
      far.normal = outward;
      far.far_side = true;
      out.contacts.push_back(far);
    }
  }
  if (options.refine_normals) RefineNormals(n, options.refine_radius, out.contacts);
  return out;
}

}  // namespace ecvgrasp
