// SPDX-License-Identifier: MIT
#include "render/osmesa/views.h"

#include <fmt/format.h>

#include <cmath>

#include "core/common/errors.h"
#include "core/common/units.h"
#include "core/geometry/pose.h"

namespace ecvgrasp {
void InspectionViewOptions::Check() const {
  auto fail = [](const char* field, const std::string& what) {
    throw InputError("--set", std::string("views.") + field, what);
  };
  if (width < 16 || width > 4096)
    fail("width", fmt::format("must be in [16, 4096] px, got {}", width));
  if (ring_views < 0 || ring_views > 72) {
    fail("ring_views", fmt::format("must be in [0, 72], got {}", ring_views));
  }
  if (!(elevation_deg > 0 && elevation_deg < 90)) {
    fail("elevation_deg", fmt::format("must be in (0, 90) deg, got {}", elevation_deg));
  }
  if (!(fov_deg > 5 && fov_deg < 150)) {
    fail("fov_deg", fmt::format("must be in (5, 150) deg, got {}", fov_deg));
  }
  if (!(margin >= 1 && margin < 10))
    fail("margin", fmt::format("must be in [1, 10), got {}", margin));
  if (!(min_radius > 0 && min_radius < 10)) {
    fail("min_radius", fmt::format("must be in (0, 10) m, got {}", min_radius));
  }
  if (picture_width < 16 || picture_width > 1024) {
    fail("picture_width", fmt::format("must be in [16, 1024] px, got {}", picture_width));
  }
  if (animation_frames < 2 || animation_frames > 120) {
    fail("animation_frames", fmt::format("must be in [2, 120], got {}", animation_frames));
  }
}

PinholeCamera ScaledCamera(const PinholeCamera& camera, int width, int height) {
  // Pixel (c, r) covers [c - 0.5, c + 0.5): the image edges are at u = -0.5 and u = width - 0.5,
  // so u' + 0.5 = s (u + 0.5).
  const double sx = static_cast<double>(width) / camera.width;
  const double sy = static_cast<double>(height) / camera.height;
  PinholeCamera out = camera;
  out.width = width;
  out.height = height;
  out.fx = camera.fx * sx;
  out.fy = camera.fy * sy;
  out.cx = (camera.cx + 0.5) * sx - 0.5;
  out.cy = (camera.cy + 0.5) * sy - 0.5;
  return out;
}

Eigen::Isometry3d ViewWorldFromCam(const StereoRig& rig) {
  return rig.world_from_cam ? *rig.world_from_cam : Eigen::Isometry3d::Identity();
}

Eigen::Vector3d ViewUp(const StereoRig& rig) {
  if (rig.world_from_cam) return Eigen::Vector3d::UnitZ();
  return rig.table_plane_in_cam ? Eigen::Vector3d(rig.table_plane_in_cam->head<3>().normalized())
                                : Eigen::Vector3d(-Eigen::Vector3d::UnitY());
}

std::vector<InspectionView> MakeInspectionViews(const StereoRig& rig,
                                                const Eigen::AlignedBox3d& focus_in_world,
                                                const InspectionViewOptions& options) {
  options.Check();
  const Eigen::Isometry3d world_from_cam = ViewWorldFromCam(rig);
  const int width = options.width;
  const int height = std::max(
      16, static_cast<int>(std::lround(1.0 * width * rig.camera.height / rig.camera.width)));
  std::vector<InspectionView> views;
  views.push_back(
      {"camera", "Left camera", ScaledCamera(rig.camera, width, height), world_from_cam});

  const Eigen::Vector3d up = ViewUp(rig);
  Eigen::Vector3d centre = world_from_cam * Eigen::Vector3d(0, 0, 0.7);  // nothing to focus on
  double radius = options.min_radius;
  if (!focus_in_world.isEmpty()) {
    centre = focus_in_world.center();
    radius = std::max(radius, 0.5 * focus_in_world.diagonal().norm());
  }
  // Fit the sphere in the narrower field of view.
  const double half_fov_x = 0.5 * options.fov_deg * kDegToRad;
  const double half_fov_y = std::atan(std::tan(half_fov_x) * height / width);
  const double distance = options.margin * radius / std::sin(std::min(half_fov_x, half_fov_y));
  PinholeCamera ring_camera;
  ring_camera.width = width;
  ring_camera.height = height;
  ring_camera.fx = ring_camera.fy = 0.5 * width / std::tan(half_fov_x);
  ring_camera.cx = 0.5 * width - 0.5;
  ring_camera.cy = 0.5 * height - 0.5;

  // In-plane axes: a = towards the left camera projected on the support plane, b = up x a.
  Eigen::Vector3d a = world_from_cam.translation() - centre;
  a -= a.dot(up) * up;
  if (a.norm() < 1e-9) a = up.unitOrthogonal();
  a.normalize();
  const Eigen::Vector3d b = up.cross(a);
  const double elevation = options.elevation_deg * kDegToRad;
  for (int i = 0; i < options.ring_views; ++i) {
    const double azimuth = 2.0 * kPi * i / options.ring_views;
    const Eigen::Vector3d dir =
        std::cos(elevation) * (std::cos(azimuth) * a + std::sin(azimuth) * b) +
        std::sin(elevation) * up;
    const Eigen::Vector3d eye = centre + distance * dir;
    views.push_back({fmt::format("ring-{}", i),
                     fmt::format("Ring view {} of {} ({:.0f}° round, {:.0f}° up)", i + 1,
                                 options.ring_views, azimuth * kRadToDeg, options.elevation_deg),
                     ring_camera, LookAt(eye, centre, up)});
  }
  return views;
}

}  // namespace ecvgrasp
