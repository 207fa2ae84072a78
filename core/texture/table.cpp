// SPDX-License-Identifier: MIT
#include "core/texture/table.h"

#include <cmath>
#include <random>

#include "core/common/errors.h"
#include "core/common/units.h"
#include "core/geometry/plane.h"

namespace ecvgrasp {

namespace {

// Orients n.x + d = 0 so that the camera centre (the origin) is on the positive side.
Eigen::Vector4d TowardsCamera(Eigen::Vector4d plane) {
  plane /= plane.head<3>().norm();
  if (plane.w() < 0) plane = -plane;
  return plane;
}
}  // namespace

void TableOptions::Check() const {
  auto fail = [](const char* field, const std::string& what) {
    throw InputError("--set", std::string("table.") + field, what);
  };
  if (!(on_table_tolerance >= 0)) fail("on_table_tolerance", "must be >= 0 m");
  if (ransac_iterations < 1) fail("ransac_iterations", "must be >= 1");
  if (!(ransac_inlier_distance > 0)) fail("ransac_inlier_distance", "must be > 0 m");
  if (!(ransac_max_angle_deg > 0 && ransac_max_angle_deg <= 180)) {
    fail("ransac_max_angle_deg", "must be in (0, 180] deg");
  }
  if (!(min_inlier_fraction >= 0 && min_inlier_fraction <= 1)) {
    fail("min_inlier_fraction", "must be in [0, 1]");
  }
  if (!(is_table_max_angle_deg > 0 && is_table_max_angle_deg <= 180)) {
    fail("is_table_max_angle_deg", "must be in (0, 180] deg");
  }
}

const char* ToString(TablePlane::Source s) {
  switch (s) {
    case TablePlane::Source::kCalibration:
      return "calibration";
    case TablePlane::Source::kRansac:
      return "ransac";
    case TablePlane::Source::kNone:
      break;
  }
  return "none";
}

std::ostream& operator<<(std::ostream& os, const TablePlane& t) {
  return os << "TablePlane{" << ToString(t.source) << ", [" << t.plane_in_cam.transpose() << "], "
            << t.inliers << " inliers}";
}

TablePlane FindTablePlane(const std::vector<Texlet>& texlets, const StereoRig& rig,
                          const TableOptions& options) {
  options.Check();
  TablePlane table;
  if (options.use_calibration && rig.table_plane_in_cam) {
    table.source = TablePlane::Source::kCalibration;
    table.plane_in_cam = TowardsCamera(*rig.table_plane_in_cam);
    return table;
  }
  const int n = static_cast<int>(texlets.size());
  if (n < 3) return table;
  const double cos_max = std::cos(options.ransac_max_angle_deg * kDegToRad);
  auto inliers_of = [&](const Eigen::Vector4d& plane, std::vector<Eigen::Vector3d>* pts) {
    int count = 0;
    for (const Texlet& t : texlets) {
      if (std::abs(SignedDistance(plane, t.position)) > options.ransac_inlier_distance) continue;
      if (std::abs(t.normal.dot(plane.head<3>())) < cos_max) continue;
      ++count;
      if (pts) pts->push_back(t.position);
    }
    return count;
  };
  std::mt19937 rng(static_cast<std::mt19937::result_type>(options.seed));
  std::uniform_int_distribution<int> pick(0, n - 1);
  Eigen::Vector4d best = Eigen::Vector4d::Zero();
  int best_count = 0;
  for (int it = 0; it < options.ransac_iterations; ++it) {
    const int a = pick(rng), b = pick(rng), c = pick(rng);
    if (a == b || b == c || a == c) continue;
    const Eigen::Vector3d normal = (texlets[b].position - texlets[a].position)
                                       .cross(texlets[c].position - texlets[a].position);
    if (normal.norm() < 1e-12) continue;
    const Eigen::Vector4d plane = TowardsCamera(PlaneFromPointNormal(texlets[a].position, normal));
    const int count = inliers_of(plane, nullptr);
    if (count > best_count) {
      best_count = count;
      best = plane;
    }
  }
  if (best_count < 3 || best_count < options.min_inlier_fraction * n) return table;
  // Least-squares refinement on the inliers, twice (the set moves with the plane).
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<Eigen::Vector3d> pts;
    inliers_of(best, &pts);
    const PlaneFit fit = FitPlane(pts);
    if (!fit.valid) break;
    best = TowardsCamera(PlaneFromPointNormal(fit.centroid, fit.normal));
  }
  table.source = TablePlane::Source::kRansac;
  table.plane_in_cam = best;
  table.inliers = inliers_of(best, nullptr);
  return table;
}

void FlagOnTable(const TablePlane& table, const TableOptions& options, std::vector<Texlet>& texlets,
                 std::vector<Surfling>& surflings, std::vector<Surface>& surfaces) {
  options.Check();
  const bool found = table.found();
  auto on = [&](const Eigen::Vector3d& p) {
    return found && SignedDistance(table.plane_in_cam, p) <= options.on_table_tolerance;
  };
  for (Texlet& t : texlets) t.on_table = on(t.position);
  for (Surfling& s : surflings) s.on_table = on(s.centre);
  const Eigen::Vector3d up = table.plane_in_cam.head<3>();
  const double cos_table = std::cos(options.is_table_max_angle_deg * kDegToRad);
  for (Surface& f : surfaces) {
    int on_count = 0;
    for (SurflingId s : f.surflings) on_count += surflings[s.value].on_table ? 1 : 0;
    f.on_table = found && 2 * on_count >= static_cast<int>(f.surflings.size());
    f.is_table = f.on_table && std::abs(f.normal.dot(up)) >= cos_table;
  }
}

}  // namespace ecvgrasp
