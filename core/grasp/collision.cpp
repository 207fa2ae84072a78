// SPDX-License-Identifier: MIT
#include "core/grasp/collision.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "core/common/errors.h"
#include "core/hand/shapes.h"

namespace ecvgrasp {

using Eigen::Vector3d;
using Eigen::Vector3i;

void CollisionOptions::Check(const char* stage) const {
  const std::string s = stage;
  if (!(margin >= 0 && margin < 0.05)) {
    throw InputError("--set", s + ".collision_margin", "must be in [0, 0.05) m");
  }
  if (!(occupied_depth >= 0 && occupied_depth <= 0.3)) {
    throw InputError("--set", s + ".occupied_depth", "must be in [0, 0.3] m");
  }
  if (!(occupied_step > 0.001 && occupied_step <= 0.1)) {
    throw InputError("--set", s + ".occupied_step", "must be in (0.001, 0.1] m");
  }
  if (!(table_margin >= 0 && table_margin < 0.05)) {
    throw InputError("--set", s + ".table_margin", "must be in [0, 0.05) m");
  }
}

VisualScene::VisualScene(const std::vector<Texlet>& texlets,
                         const std::vector<LineSegment3D>& segments, const TablePlane* table,
                         const CollisionOptions& options)
    : options_(options) {
  if (table && table->found()) table_plane_ = table->plane_in_cam;
  std::vector<Vector3d> pts;
  const int column = static_cast<int>(std::floor(options.occupied_depth / options.occupied_step));
  for (const Texlet& t : texlets) {
    pts.push_back(t.position);
    if (t.on_table) continue;  // below the table is the table test's business
    for (int k = 1; k <= column; ++k)
      pts.push_back(t.position - k * options.occupied_step * t.normal);
  }
  for (const LineSegment3D& s : segments) pts.push_back(s.position);
  if (pts.empty()) {
    cell_start_ = {0};
    return;
  }
  Vector3d lo = pts[0], hi = pts[0];
  for (const Vector3d& p : pts) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  origin_ = lo;
  // Cells of 2 cm, at most 256 per axis (a larger scene gets larger cells).
  cell_ = std::max(0.02, (hi - lo).maxCoeff() / 255.0);
  for (int a = 0; a < 3; ++a) dims_[a] = static_cast<int>((hi[a] - lo[a]) / cell_) + 1;
  const auto index = [&](const Vector3d& p) {
    const Vector3i c =
        ((p - origin_) / cell_).cast<int>().cwiseMax(0).cwiseMin(dims_ - Vector3i::Ones());
    return (static_cast<long>(c.z()) * dims_.y() + c.y()) * dims_.x() + c.x();
  };
  const long cells = static_cast<long>(dims_.x()) * dims_.y() * dims_.z();
  std::vector<int> count(cells + 1, 0);
  for (const Vector3d& p : pts) ++count[index(p) + 1];
  std::partial_sum(count.begin(), count.end(), count.begin());
  cell_start_ = count;
  points_.resize(pts.size());
  std::vector<int> fill(count.begin(), count.end() - 1);
  for (const Vector3d& p : pts) points_[fill[index(p)]++] = p;
}

std::optional<DiscardReason> VisualScene::Check(const HandModel& hand,
                                                const Eigen::Isometry3d& cam_from_hand,
                                                const JointVector& q) const {
  const std::vector<PlacedShape> shapes = PlaceHandShapes(hand, cam_from_hand, q);
  if (table_plane_) {
    for (const PlacedShape& s : shapes) {
      if (LowestAbovePlane(s, *table_plane_) < -options_.table_margin) {
        return DiscardReason::kTableCollision;
      }
    }
  }
  if (points_.empty()) return std::nullopt;
  for (const PlacedShape& s : shapes) {
    const Vector3d c = s.world_from_shape.translation();
    const double r = s.bounding_radius;
    const Vector3i lo = ((c.array() - r - origin_.array()) / cell_).floor().cast<int>().max(0);
    const Vector3i hi = ((c.array() + r - origin_.array()) / cell_)
                            .floor()
                            .cast<int>()
                            .min((dims_ - Vector3i::Ones()).array());
    if ((lo.array() > hi.array()).any()) continue;  // outside every feature
    for (int z = lo.z(); z <= hi.z(); ++z) {
      for (int y = lo.y(); y <= hi.y(); ++y) {
        const long row = (static_cast<long>(z) * dims_.y() + y) * dims_.x();
        const int end = cell_start_[row + hi.x() + 1];
        for (int i = cell_start_[row + lo.x()]; i < end; ++i) {
          const Vector3d& p = points_[i];
          if ((p - c).squaredNorm() > r * r) continue;
          if (s.SignedDistance(p) < -options_.margin) return DiscardReason::kVisualCollision;
        }
      }
    }
  }
  return std::nullopt;
}

}  // namespace ecvgrasp
