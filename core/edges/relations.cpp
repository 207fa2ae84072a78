// SPDX-License-Identifier: MIT
#include "core/edges/relations.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/common/errors.h"
#include "core/common/units.h"
#include "core/geometry/colour.h"

namespace ecvgrasp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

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
  if (!(between_max_off_plane > 0)) fail("between_max_off_plane", "must be > 0 m");
  if (!(between_noise_sigmas >= 0 && between_noise_sigmas <= 10)) {
    fail("between_noise_sigmas", "must be in [0, 10] depth sigmas");
  }
  if (!(between_min_points >= 0)) fail("between_min_points", "must be >= 0");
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

std::vector<bool> ContoursOnTable(const std::vector<Contour>& contours, const StereoRig& rig,
                                  const RelationOptions& options) {
  std::vector<bool> on_table(contours.size(), false);
  if (!rig.table_plane_in_cam) return on_table;
  const Eigen::Vector4d& plane = *rig.table_plane_in_cam;
  for (size_t i = 0; i < contours.size(); ++i) {
    const auto near = std::count_if(
        contours[i].points.begin(), contours[i].points.end(), [&](const Eigen::Vector3d& p) {
          return plane.head<3>().dot(p) + plane.w() <= options.table_distance;
        });
    on_table[i] = near >= options.table_fraction * static_cast<double>(contours[i].points.size());
  }
  return on_table;
}

ContourViews::ContourViews(const std::vector<Contour>& contours,
                           const std::vector<LineSegment3D>& segments)
    : contours_(contours), image_(contours.size()), sigma_(contours.size()), box_(contours.size()) {
  for (size_t k = 0; k < contours.size(); ++k) {
    const Contour& c = contours[k];
    Eigen::Vector4d b(kInf, kInf, -kInf, -kInf);
    for (size_t m = 0; m < c.points.size(); ++m) {
      const Eigen::Vector3d& p = c.points[m];
      const Eigen::Vector2d q = p.head<2>() / std::max(1e-9, p.z());
      image_[k].push_back(q);
      b = Eigen::Vector4d(std::min(b[0], q.x()), std::min(b[1], q.y()), std::max(b[2], q.x()),
                          std::max(b[3], q.y()));
      const bool known = !segments.empty() && m < c.segments.size() && c.segments[m] >= 0 &&
                         c.segments[m] < static_cast<int>(segments.size());
      sigma_[k].push_back(known ? segments[c.segments[m]].depth_sigma : 0.0);
    }
    box_[k] = b;
  }
}

void ContourViews::TestBetween(size_t i, size_t j, const RelationOptions& options,
                               ContourRelation& r) const {
  r.between_tested = true;
  r.points_between = r.off_plane_between = 0;
  r.seen_through = false;
  if (options.between_min_points <= 0 || image_[i].empty() || image_[j].empty()) return;
  const Contour& a = contours_[i];
  const Contour& b = contours_[j];
  // The quadrilateral a.front, a.back, b's end near a.back, b's end near a.front.
  const bool same = a.direction.dot(b.direction) >= 0;
  const std::array<Eigen::Vector2d, 4> quad = {image_[i].front(), image_[i].back(),
                                               same ? image_[j].back() : image_[j].front(),
                                               same ? image_[j].front() : image_[j].back()};
  Eigen::Vector4d qb(kInf, kInf, -kInf, -kInf);
  for (const Eigen::Vector2d& q : quad) {
    qb = Eigen::Vector4d(std::min(qb[0], q.x()), std::min(qb[1], q.y()), std::max(qb[2], q.x()),
                         std::max(qb[3], q.y()));
  }
  // Even-odd crossing test: also right for a concave quadrilateral, and a crossed one (the
  // contours' image lines cross) counts its two triangles.
  auto inside = [&](const Eigen::Vector2d& q) {
    bool in = false;
    for (int e = 0, f = 3; e < 4; f = e++) {
      const Eigen::Vector2d& u = quad[e];
      const Eigen::Vector2d& v = quad[f];
      if ((u.y() > q.y()) != (v.y() > q.y()) &&
          q.x() < (v.x() - u.x()) * (q.y() - u.y()) / (v.y() - u.y()) + u.x()) {
        in = !in;
      }
    }
    return in;
  };
  const Eigen::Vector3d mid = 0.5 * (a.centre + b.centre);
  const double d2 = options.between_max_off_plane * options.between_max_off_plane;
  for (size_t k = 0; k < contours_.size(); ++k) {
    if (k == i || k == j) continue;
    const Eigen::Vector4d& bk = box_[k];
    if (bk[0] > qb[2] || bk[2] < qb[0] || bk[1] > qb[3] || bk[3] < qb[1]) continue;
    const Contour& c = contours_[k];
    for (size_t m = 0; m < image_[k].size(); ++m) {
      if (!inside(image_[k][m])) continue;
      ++r.points_between;
      const Eigen::Vector3d& p = c.points[m];
      // A depth error moves the point along its viewing ray, p / z per metre of depth.
      const double along_normal =
          options.between_noise_sigmas * sigma_[k][m] * std::abs(r.normal.dot(p)) / p.z();
      const double off = r.normal.dot(p - mid);
      if (off * off > d2 + along_normal * along_normal) ++r.off_plane_between;
    }
  }
  r.seen_through = r.off_plane_between >= options.between_min_points;
}

std::vector<ContourPair> FindContourPairs(const std::vector<Contour>& contours,
                                          const std::vector<LineSegment3D>& segments,
                                          const StereoRig& rig, const RelationOptions& options) {
  options.Check();
  const std::vector<bool> on_table = ContoursOnTable(contours, rig, options);
  const ContourViews views(contours, segments);
  std::vector<ContourPair> out;
  for (size_t i = 0; i < contours.size(); ++i) {
    for (size_t j = i + 1; j < contours.size(); ++j) {
      ContourRelation r = EvaluatePair(contours[i], contours[j], rig, options);
      if (r.degenerate || !r.coplanar || !r.cocoloured) continue;
      const bool table = on_table[i] || on_table[j];
      if (!table) {
        views.TestBetween(i, j, options, r);
        if (r.seen_through) continue;
      }
      ContourPair p;
      p.a = std::min(contours[i].id, contours[j].id);
      p.b = std::max(contours[i].id, contours[j].id);
      p.coplanarity_angle = r.coplanarity_angle;
      p.colour_distance = r.colour_distance;
      p.normal = r.normal;
      p.on_table = table;
      out.push_back(p);
    }
  }
  std::sort(out.begin(), out.end(), [](const ContourPair& x, const ContourPair& y) {
    return x.a.value != y.a.value ? x.a.value < y.a.value : x.b.value < y.b.value;
  });
  return out;
}

std::vector<ContourPair> FindContourPairs(const std::vector<Contour>& contours,
                                          const StereoRig& rig, const RelationOptions& options) {
  return FindContourPairs(contours, {}, rig, options);
}

}  // namespace ecvgrasp
