// SPDX-License-Identifier: MIT
#include "core/texture/surface.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/common/errors.h"
#include "core/common/units.h"
#include "core/geometry/plane.h"
#include "core/texture/union_find.h"

namespace ecvgrasp {

namespace {}

void SurfaceOptions::Check() const {
  auto fail = [](const char* field, const std::string& what) {
    throw InputError("--set", std::string("surfaces.") + field, what);
  };
  if (!(max_normal_angle_deg > 0 && max_normal_angle_deg <= 180)) {
    fail("max_normal_angle_deg", "must be in (0, 180] deg");
  }
  if (!(max_plane_distance_spacings > 0)) fail("max_plane_distance_spacings", "must be > 0");
  if (!(max_step_spacings > 0)) fail("max_step_spacings", "must be > 0");
  if (!(noise_sigmas >= 0 && std::isfinite(noise_sigmas))) fail("noise_sigmas", "must be >= 0");
  if (!(corner_angle_deg > 0 && corner_angle_deg <= 180)) {
    fail("corner_angle_deg", "must be in (0, 180] deg");
  }
}

bool Surface::operator==(const Surface& o) const {
  return id == o.id && surflings == o.surflings && boundary_surflings == o.boundary_surflings &&
         texlet_count == o.texlet_count && centroid == o.centroid && normal == o.normal &&
         plane_rms == o.plane_rms && on_table == o.on_table && is_table == o.is_table;
}

std::ostream& operator<<(std::ostream& os, const Surface& s) {
  os << "Surface{id " << s.id << ", " << s.surflings.size() << " surflings ("
     << s.boundary_surflings.size() << " boundary), " << s.texlet_count << " texlets, c ["
     << s.centroid.transpose() << "], n [" << s.normal.transpose() << "]";
  if (s.is_table) os << ", table";
  if (s.on_table && !s.is_table) os << ", on table";
  return os << "}";
}

std::vector<std::pair<SurflingId, SurflingId>> NeighbouringSurflings(
    const std::vector<Texlet>& texlets) {
  std::vector<std::pair<SurflingId, SurflingId>> pairs;
  auto add = [&](SurflingId a, SurflingId b) {
    if (!a.valid() || !b.valid() || a == b) return;
    pairs.emplace_back(std::min(a, b), std::max(a, b));
  };
  for (const Texlet& t : texlets) {
    if (!t.surfling.valid()) continue;
    for (TexletId j : t.neighbours) {
      const Texlet& u = texlets[j.value];
      if (u.surfling.valid()) {
        add(t.surfling, u.surfling);
        continue;
      }
      // Bridge over one texlet that no surfling took (e.g. a mixed colour at a print edge).
      for (TexletId k : u.neighbours) add(t.surfling, texlets[k.value].surfling);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

SurflingLinkTest TestSurflingLink(const Surfling& a, const Surfling& b, const HexGrid& grid,
                                  const StereoRig& rig, const SurfaceOptions& o,
                                  SurflingLinkMeasure* measure) {
  const double spacing_a = GridSpacingAt(grid, rig, a.centre.z());
  const double spacing_b = GridSpacingAt(grid, rig, b.centre.z());
  const Eigen::Vector3d d = b.centre - a.centre;
  const double dist_a = std::abs(a.normal.dot(d));
  const double dist_b = std::abs(b.normal.dot(d));
  const Eigen::Vector3d mid = 0.5 * (a.centre + b.centre);
  const double spacing_mid = GridSpacingAt(grid, rig, mid.z());
  const double step = std::abs(a.normal.dot(mid - a.centre) - b.normal.dot(mid - b.centre));
  const double angle = std::acos(std::clamp(a.normal.dot(b.normal), -1.0, 1.0));
  // The pair's own noise: centres along their normals, normals tilting over the lever arm.
  const double k = o.noise_sigmas;
  const double centre_var = a.centre_sigma * a.centre_sigma + b.centre_sigma * b.centre_sigma;
  // The lever of a normal's tilt: the centres' distance along the planes, not across them.
  const Eigen::Vector3d n_mean = (a.normal + b.normal).normalized();
  const double lever2 = (d - n_mean.dot(d) * n_mean).squaredNorm();
  const double na2 = a.normal_sigma * a.normal_sigma, nb2 = b.normal_sigma * b.normal_sigma;
  // The angle's allowance is at most max_normal_angle_deg itself (a limit of at most 1.41 times
  // the option), as for texlet links: folds between faces stay cut however noisy the normals.
  const double angle_deg =
      BeyondNoise(angle, std::min(k * std::sqrt(na2 + nb2), o.max_normal_angle_deg * kDegToRad)) *
      kRadToDeg;
  const double plane_a = BeyondNoise(dist_a, k * std::sqrt(centre_var + lever2 * na2)) / spacing_a;
  const double plane_b = BeyondNoise(dist_b, k * std::sqrt(centre_var + lever2 * nb2)) / spacing_b;
  const double step_s =
      BeyondNoise(step, k * std::sqrt(centre_var + 0.25 * lever2 * (na2 + nb2))) / spacing_mid;
  if (measure) {
    measure->angle_deg = angle_deg;
    measure->plane_distance_spacings = std::max(plane_a, plane_b);
    measure->step_spacings = step_s;
  }
  if (angle_deg > o.max_normal_angle_deg) return SurflingLinkTest::kNormalAngle;
  if (plane_a > o.max_plane_distance_spacings || plane_b > o.max_plane_distance_spacings) {
    return SurflingLinkTest::kPlaneDistance;
  }
  if (step_s > o.max_step_spacings) return SurflingLinkTest::kStep;
  return SurflingLinkTest::kPass;
}

namespace {

// Outward boundary direction of surfling s (in its plane) from the grid cells next to its
// texlets that are not part of its surface; false when s has none. A neighbour counts as part
// of the surface when it is in it, when it belongs to no surfling but lies on s's plane (a
// texlet whose colour pool was too small), or when it is an empty cell that is mostly
// surrounded by the surface (a hole in the disparity, not an edge).
bool BoundaryDirection(const std::vector<Texlet>& texlets, const std::vector<Surfling>& surflings,
                       const std::vector<int>& texlet_of_cell, const Surfling& s,
                       const HexGrid& grid, const StereoRig& rig, double plane_tolerance,
                       Eigen::Vector3d& direction) {
  const Eigen::Vector3d& n = s.normal;
  auto in_surface = [&](int texlet) {
    const Texlet& u = texlets[texlet];
    if (u.surfling.valid()) return surflings[u.surfling.value].surface == s.surface;
    return std::abs(n.dot(u.position - s.centre)) <= plane_tolerance;
  };
  auto is_hole = [&](int row, int col) {
    int around = 0;
    for (int k = 0; k < kHexDirections; ++k) {
      int nr, nc;
      grid.Neighbour(row, col, k, nr, nc);
      if (!grid.Contains(nr, nc)) continue;
      const int j = texlet_of_cell[nr * grid.cols + nc];
      around += j >= 0 && in_surface(j);
    }
    return around >= 4;
  };
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  bool boundary = false;
  int vectors = 0;
  for (TexletId tid : s.texlets) {
    const Texlet& t = texlets[tid.value];
    for (int k = 0; k < kHexDirections; ++k) {
      int nr, nc;
      grid.Neighbour(t.grid_row, t.grid_col, k, nr, nc);
      const TexletId j = t.grid_neighbours[k];
      if (j.valid() && in_surface(j.value)) continue;
      if (!j.valid() && grid.Contains(nr, nc) && is_hole(nr, nc)) continue;
      boundary = true;
      const Eigen::Vector2d px = grid.Centre(nr, nc);
      const Eigen::Vector3d ray = rig.camera.RayZ1(px.x(), px.y());
      const double denom = n.dot(ray);
      if (std::abs(denom) < 1e-9) continue;
      const double lambda = n.dot(s.centre) / denom;
      if (!(lambda > 0)) continue;
      Eigen::Vector3d v = lambda * ray - s.centre;
      v -= v.dot(n) * n;
      if (!(v.norm() > 1e-9)) continue;
      v.normalize();
      if (vectors == 0) first = v;
      sum += v;
      ++vectors;
    }
  }
  if (!boundary) return false;
  // Opposite boundaries cancel on a strip one surfling wide; point to one side then.
  if (vectors == 0) {
    direction = s.major_axis;
  } else if (sum.norm() < 0.25 * vectors) {
    direction = first;
  } else {
    direction = sum.normalized();
  }
  return true;
}

}  // namespace

std::vector<Surface> BuildSurfaces(const std::vector<Texlet>& texlets,
                                   std::vector<Surfling>& surflings, const HexGrid& grid,
                                   const StereoRig& rig, const SurfaceOptions& options) {
  options.Check();
  const auto pairs = NeighbouringSurflings(texlets);
  internal::UnionFind uf(static_cast<int>(surflings.size()));
  for (const auto& [a, b] : pairs) {
    if (TestSurflingLink(surflings[a.value], surflings[b.value], grid, rig, options) ==
        SurflingLinkTest::kPass) {
      uf.Union(a.value, b.value);
    }
  }
  std::vector<Surface> surfaces;
  for (const std::vector<int>& group : uf.Groups()) {
    Surface f;
    f.id = SurfaceId(static_cast<int>(surfaces.size()));
    std::vector<Eigen::Vector3d> pts;
    for (int i : group) {
      f.surflings.push_back(SurflingId(i));
      surflings[i].surface = f.id;
      for (TexletId t : surflings[i].texlets) pts.push_back(texlets[t.value].position);
    }
    f.texlet_count = static_cast<int>(pts.size());
    const PlaneFit fit = FitPlane(pts);
    f.centroid = fit.centroid;
    f.normal = fit.normal;
    if (!fit.valid) f.normal = surflings[group.front()].normal;
    if (f.normal.dot(f.centroid) > 0) f.normal = -f.normal;
    double ss = 0;
    for (const auto& p : pts) ss += std::pow(f.normal.dot(p - f.centroid), 2);
    f.plane_rms = pts.empty() ? 0 : std::sqrt(ss / pts.size());
    surfaces.push_back(std::move(f));
  }

  std::vector<int> texlet_of_cell(static_cast<size_t>(grid.rows) * grid.cols, -1);
  for (const Texlet& t : texlets) texlet_of_cell[t.grid_row * grid.cols + t.grid_col] = t.id.value;
  for (Surfling& s : surflings) {
    const double tolerance =
        options.max_plane_distance_spacings * GridSpacingAt(grid, rig, s.centre.z());
    s.boundary = BoundaryDirection(texlets, surflings, texlet_of_cell, s, grid, rig, tolerance,
                                   s.boundary_direction);
    s.corner = false;
    if (!s.boundary) {
      s.boundary_direction.setZero();
      s.boundary_point.setZero();
      continue;
    }
    double reach = 0;
    for (TexletId t : s.texlets) {
      reach = std::max(reach, (texlets[t.value].position - s.centre).dot(s.boundary_direction));
    }
    s.boundary_point =
        s.centre + (reach + 0.5 * GridSpacingAt(grid, rig, s.centre.z())) * s.boundary_direction;
  }
  const double cos_corner = std::cos(options.corner_angle_deg * kDegToRad);
  for (const auto& [a, b] : pairs) {
    Surfling& sa = surflings[a.value];
    Surfling& sb = surflings[b.value];
    if (sa.surface != sb.surface || !sa.boundary || !sb.boundary) continue;
    if (sa.boundary_direction.dot(sb.boundary_direction) < cos_corner) {
      sa.corner = true;
      sb.corner = true;
    }
  }
  for (const Surfling& s : surflings) {
    if (s.boundary) surfaces[s.surface.value].boundary_surflings.push_back(s.id);
  }
  return surfaces;
}

}  // namespace ecvgrasp
