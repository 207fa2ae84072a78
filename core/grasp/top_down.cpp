// SPDX-License-Identifier: MIT
#include "core/grasp/top_down.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <random>

#include "core/common/errors.h"
#include "core/common/units.h"
#include "core/texture/union_find.h"

namespace ecvgrasp {

using Eigen::Vector2d;
using Eigen::Vector3d;

namespace internal {

std::vector<std::vector<int>> ClusterPoints(const std::vector<CloudPoint>& points, double cell,
                                            int min_points) {
  using Key = std::array<int, 3>;
  std::map<Key, int> first_of_cell;  // a cell's first point
  std::vector<Key> key(points.size());
  UnionFind uf(static_cast<int>(points.size()));
  for (size_t i = 0; i < points.size(); ++i) {
    const Vector3d c = (points[i].position / cell).array().floor();
    key[i] = {static_cast<int>(c.x()), static_cast<int>(c.y()), static_cast<int>(c.z())};
    const auto [it, inserted] = first_of_cell.emplace(key[i], static_cast<int>(i));
    if (!inserted) uf.Union(it->second, static_cast<int>(i));
  }
  // Occupied cells touching (26-neighbourhood) are one object.
  for (const auto& [k, first] : first_of_cell) {
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = first_of_cell.find({k[0] + dx, k[1] + dy, k[2] + dz});
          if (it != first_of_cell.end()) uf.Union(first, it->second);
        }
  }
  std::vector<std::vector<int>> groups;
  for (std::vector<int>& g : uf.Groups())
    if (static_cast<int>(g.size()) >= min_points) groups.push_back(std::move(g));
  std::stable_sort(groups.begin(), groups.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return groups;
}

}  // namespace internal

void TopDownOptions::Check() const {
  const auto fail = [](const char* field, const char* what) {
    throw InputError("--set", std::string("top_down.") + field, what);
  };
  if (!(candidates >= 1 && candidates <= 10000)) fail("candidates", "must be in [1, 10000]");
  if (!(max_draws >= 1 && max_draws <= 1000000)) fail("max_draws", "must be in [1, 1000000]");
  if (!(cluster_cell >= 0.002 && cluster_cell <= 0.05))
    fail("cluster_cell", "must be in [0.002, 0.05] m");
  if (!(min_cluster_points >= 1 && min_cluster_points <= 1000000))
    fail("min_cluster_points", "must be in [1, 1000000]");
  if (!(band_half_width > 0 && band_half_width <= 0.05))
    fail("band_half_width", "must be in (0, 0.05] m");
  if (!(grasp_depth >= 0 && grasp_depth <= 0.2)) fail("grasp_depth", "must be in [0, 0.2] m");
  if (!(min_contact_height >= 0 && min_contact_height <= 0.2))
    fail("min_contact_height", "must be in [0, 0.2] m");
  if (seed < 0) fail("seed", "must be >= 0");
}

BaselineGrasps SampleTopDownGrasps(const ObjectCloud& cloud, const BaselineHand& hand,
                                   const TopDownOptions& o) {
  o.Check();
  hand.grasps->Check();
  BaselineGrasps out;
  out.label = kTopDownLabel;
  if (!cloud.has_table) {
    out.notes.push_back("no table plane: no top-down grasps");
    return out;
  }
  const GraspOptions& g = *hand.grasps;
  const std::vector<CloudPoint>& pts = cloud.points;
  const std::vector<std::vector<int>> objects =
      internal::ClusterPoints(pts, o.cluster_cell, o.min_cluster_points);
  if (objects.empty()) {
    out.notes.push_back("no object above the table: no top-down grasps");
    return out;
  }
  // The table plane's frame: n up, e1 and e2 in the plane; a point is x e1 + y e2 + (h - d) n.
  const Vector3d n = cloud.table_plane.head<3>();
  const double d = cloud.table_plane[3];
  Vector3d e1 = Vector3d::UnitX() - n.x() * n;
  e1 = e1.norm() > 1e-3 ? Vector3d(e1.normalized()) : n.unitOrthogonal();
  const Vector3d e2 = n.cross(e1);
  const auto on_plane = [&](const Vector2d& xy, double h) {
    return Vector3d(xy.x() * e1 + xy.y() * e2 + (h - d) * n);
  };
  // Per object: its points on the plane (x, y) with heights, and its footprint cells.
  struct Object {
    std::vector<Vector2d> xy;
    std::vector<double> h;
    std::vector<std::pair<int, int>> cells;  // sorted, unique
  };
  // Footprint cells of half the clustering cell: a position is at most 0.7 of a cluster cell
  // off the points of the object.
  const double footprint_cell = o.cluster_cell / 2;
  std::vector<Object> objs(objects.size());
  for (size_t k = 0; k < objects.size(); ++k) {
    for (int i : objects[k]) {
      const Vector2d xy(e1.dot(pts[i].position), e2.dot(pts[i].position));
      objs[k].xy.push_back(xy);
      objs[k].h.push_back(pts[i].height);
      objs[k].cells.emplace_back(static_cast<int>(std::floor(xy.x() / footprint_cell)),
                                 static_cast<int>(std::floor(xy.y() / footprint_cell)));
    }
    auto& c = objs[k].cells;
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
  }
  std::mt19937 rng(static_cast<uint32_t>(o.seed));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int draw = 0; draw < o.max_draws && out.counts.generated < o.candidates; ++draw) {
    ++out.counts.draws;
    const size_t k = std::uniform_int_distribution<size_t>(0, objs.size() - 1)(rng);
    const Object& obj = objs[k];
    const auto cell =
        obj.cells[std::uniform_int_distribution<size_t>(0, obj.cells.size() - 1)(rng)];
    const Vector2d pos((cell.first + unit(rng)) * footprint_cell,
                       (cell.second + unit(rng)) * footprint_cell);
    const double theta = unit(rng) * kPi;
    const Vector2d u(std::cos(theta), std::sin(theta)), w(-u.y(), u.x());
    double s_min = std::numeric_limits<double>::infinity(), s_max = -s_min, top = -s_min;
    for (size_t i = 0; i < obj.xy.size(); ++i) {
      const Vector2d r = obj.xy[i] - pos;
      if (std::abs(r.dot(w)) > o.band_half_width) continue;
      const double s = r.dot(u);
      s_min = std::min(s_min, s);
      s_max = std::max(s_max, s);
      top = std::max(top, obj.h[i]);
    }
    const double span = s_max - s_min;
    if (!(span >= g.min_span && span <= g.max_span)) {
      ++out.counts.rejected;  // the line misses the object, or spans too little or too much
      continue;
    }
    const double h = std::min(top, std::max(top - o.grasp_depth, o.min_contact_height));
    const Vector3d u3 = u.x() * e1 + u.y() * e2;
    BaselineCandidate cand;
    cand.contacts = {{on_plane(pos + s_min * u, h), u3}, {on_plane(pos + s_max * u, h), -u3}};
    cand.approach = -n;
    cand.quality = {{"span", span}, {"object_points", static_cast<long>(obj.xy.size())}};
    cand.source = {{"object", static_cast<long>(k)}, {"rotation_deg", theta * kRadToDeg}};
    FinishBaselineGrasp(cand, hand, out);
  }
  if (out.counts.generated == 0)
    out.notes.push_back("no top-down grasp fits in " + std::to_string(out.counts.draws) + " draws");
  return out;
}

}  // namespace ecvgrasp
