// SPDX-License-Identifier: MIT
#include "core/edges/relations.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/common/errors.h"
#include "core/common/units.h"
#include "core/geometry/colour.h"

namespace ecvgrasp {
namespace {

// The side colour of `c` that faces `towards` in the left image (see Contour's side convention).
Eigen::Vector3f FacingColour(const Contour& c, const Eigen::Vector3d& towards,
                             const StereoRig& rig) {
  const PinholeCamera& cam = rig.camera;
  const Eigen::Vector2d p = cam.Project(c.centre);
  const Eigen::Vector2d ahead = cam.Project(c.centre + 0.01 * c.centre.z() * c.direction);
  Eigen::Vector2d t = ahead - p;
  if (t.norm() < 1e-9) return c.colour_middle;  // contour seen end-on: no sides
  t.normalize();
  const Eigen::Vector2d n(-t.y(), t.x());
  return (cam.Project(towards) - p).dot(n) > 0 ? c.colour_right : c.colour_left;
}

}  // namespace

bool ContourPair::operator==(const ContourPair& o) const {
  return a == o.a && b == o.b && coplanarity_angle == o.coplanarity_angle &&
         colour_distance == o.colour_distance && normal == o.normal && on_table == o.on_table;
}

std::ostream& operator<<(std::ostream& os, const ContourPair& p) {
  return os << fmt::format(
             "ContourPair{{{} and {}: coplanarity {:.2f} deg, colour distance {:.1f}, normal "
             "({:.3f}, {:.3f}, {:.3f}){}}}",
             p.a.value, p.b.value, p.coplanarity_angle / kDegToRad, p.colour_distance, p.normal.x(),
             p.normal.y(), p.normal.z(), p.on_table ? ", on the table" : "");
}

void RelationOptions::Check() const {
  auto fail = [](const char* field, const std::string& what) {
    throw InputError("--set", std::string("relations.") + field, what);
  };
  if (!(max_coplanarity_angle > 0 && max_coplanarity_angle <= 90)) {
    fail("max_coplanarity_angle", "must be in (0, 90] deg");
  }
  if (!(min_joining_angle >= 0 && min_joining_angle < 90)) {
    fail("min_joining_angle", "must be in [0, 90) deg");
  }
  if (!(max_colour_distance > 0)) fail("max_colour_distance", "must be > 0");
  if (!(min_distance >= 0)) fail("min_distance", "must be >= 0 m");
  if (!(max_distance > min_distance)) fail("max_distance", "must be > min_distance");
  if (!(table_distance >= 0)) fail("table_distance", "must be >= 0 m");
  if (!(table_fraction > 0 && table_fraction <= 1)) fail("table_fraction", "must be in (0, 1]");
}

ContourRelation EvaluatePair(const Contour& a, const Contour& b, const StereoRig& rig,
                             const RelationOptions& options) {
  ContourRelation r;
  const Eigen::Vector3d v = b.centre - a.centre;
  const double dist = v.norm();
  r.distance = dist;
  if (dist < options.min_distance || dist > options.max_distance || dist < 1e-9) return r;
  const Eigen::Vector3d u = v / dist;
  // Planes spanned by each contour's direction and the joining vector.
  const Eigen::Vector3d na = a.direction.cross(u), nb = b.direction.cross(u);
  r.joining_angle = std::asin(std::clamp(std::min(na.norm(), nb.norm()), 0.0, 1.0));
  const double min_sin = std::sin(options.min_joining_angle * kDegToRad);
  if (na.norm() < min_sin || nb.norm() < min_sin) return r;  // (nearly) collinear: no plane
  r.degenerate = false;
  const Eigen::Vector3d ua = na.normalized();
  Eigen::Vector3d ub = nb.normalized();
  if (ua.dot(ub) < 0) ub = -ub;
  r.coplanarity_angle = std::acos(std::clamp(ua.dot(ub), -1.0, 1.0));
  r.coplanar = r.coplanarity_angle <= options.max_coplanarity_angle * kDegToRad;
  Eigen::Vector3d normal = (ua + ub).normalized();
  const Eigen::Vector3d mid = 0.5 * (a.centre + b.centre);
  if (normal.dot(-mid) < 0) normal = -normal;  // towards the camera
  r.normal = normal;
  r.colour_distance = DeltaE(FacingColour(a, b.centre, rig), FacingColour(b, a.centre, rig));
  r.cocoloured = r.colour_distance <= options.max_colour_distance;
  return r;
}

std::vector<ContourPair> FindContourPairs(const std::vector<Contour>& contours,
                                          const StereoRig& rig, const RelationOptions& options) {
  options.Check();
  std::vector<bool> on_table(contours.size(), false);
  if (rig.table_plane_in_cam) {
    const Eigen::Vector4d& plane = *rig.table_plane_in_cam;
    for (size_t i = 0; i < contours.size(); ++i) {
      const auto near = std::count_if(
          contours[i].points.begin(), contours[i].points.end(), [&](const Eigen::Vector3d& p) {
            return plane.head<3>().dot(p) + plane.w() <= options.table_distance;
          });
      on_table[i] = near >= options.table_fraction * static_cast<double>(contours[i].points.size());
    }
  }
  std::vector<ContourPair> out;
  for (size_t i = 0; i < contours.size(); ++i) {
    for (size_t j = i + 1; j < contours.size(); ++j) {
      const ContourRelation r = EvaluatePair(contours[i], contours[j], rig, options);
      if (r.degenerate || !r.coplanar || !r.cocoloured) continue;
      ContourPair p;
      p.a = std::min(contours[i].id, contours[j].id);
      p.b = std::max(contours[i].id, contours[j].id);
      p.coplanarity_angle = r.coplanarity_angle;
      p.colour_distance = r.colour_distance;
      p.normal = r.normal;
      p.on_table = on_table[i] || on_table[j];
      out.push_back(p);
    }
  }
  std::sort(out.begin(), out.end(), [](const ContourPair& x, const ContourPair& y) {
    return x.a.value != y.a.value ? x.a.value < y.a.value : x.b.value < y.b.value;
  });
  return out;
}

}  // namespace ecvgrasp
