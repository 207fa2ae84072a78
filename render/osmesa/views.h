// SPDX-License-Identifier: MIT
// Viewpoints of the inspection renders: the left camera's own view plus a ring of cameras
// around the scene. Every view is a PinholeCamera with a world_from_cam pose in the OpenCV
// camera convention (core/geometry/camera.h), exactly as the Embree renderer uses them.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/common/options.h"
#include "core/geometry/camera.h"

namespace ecvgrasp {

struct InspectionView {
  std::string id;     // "camera", "ring-0", "ring-1", ...: file stem, [a-z0-9-]
  std::string title;  // shown to the user
  PinholeCamera camera;
  Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
};

struct InspectionViewOptions {
  int width = 640;            // px, every view; the height keeps the left camera's aspect
  int ring_views = 8;         // cameras on the ring (>= 0)
  double elevation_deg = 35;  // ring height: angle above the support plane, (0, 90)
  double fov_deg = 45;        // horizontal field of view of the ring cameras, (5, 150)
  double margin = 1.2;        // the focus sphere's radius times this fits the narrower side
  double min_radius = 0.08;   // m, smallest focus sphere (a nearly empty scene)
  int picture_width = 320;    // px: a grasp's side view and its trial animation's frames
  int animation_frames = 16;  // frames of a trial animation, spread evenly over its time

  template <class V>
  void Visit(V&& v) {
    v("width", width, "px: width of every 3D view; in [16, 4096]");
    v("ring_views", ring_views, "count: ring viewpoints around the scene; in [0, 72]");
    v("elevation_deg", elevation_deg, "deg: ring elevation above the table plane; in (0, 90)");
    v("fov_deg", fov_deg, "deg: horizontal field of view of the ring cameras; in (5, 150)");
    v("margin", margin, "factor: framing margin around the focus sphere; in [1, 10)");
    v("min_radius", min_radius, "m: radius of the smallest focus sphere; in (0, 10)");
    v("picture_width", picture_width,
      "px: width of a grasp's side view and of its trial animation frames; in [16, 1024]");
    v("animation_frames", animation_frames,
      "count: frames of each trial animation, spread over the trial; in [2, 120]");
  }
  void Check() const;  // throws InputError naming "views.<field>"
};

// `camera` scaled to `width` x `height` px: the same rays through the same relative image
// positions (pixel edges map to pixel edges), for a smaller or larger image of the same view.
PinholeCamera ScaledCamera(const PinholeCamera& camera, int width, int height);

// The views of a scene seen by `rig`. The world frame is the rig's world when it has
// world_from_cam (up = world +z, the table normal); otherwise the left camera frame, with up
// along the table plane's normal when known, else the camera's -y. `focus_in_world` is what the
// ring looks at (centre) and must keep in frame (its bounding sphere). The ring starts at the
// left camera's azimuth about the focus centre and goes round counter-clockwise seen from above.
std::vector<InspectionView> MakeInspectionViews(const StereoRig& rig,
                                                const Eigen::AlignedBox3d& focus_in_world,
                                                const InspectionViewOptions& options);

// The up direction of the views' world frame: world +z, else the table plane's normal, else the
// left camera's -y.
Eigen::Vector3d ViewUp(const StereoRig& rig);

// world_from_cam of the rig as the views use it (identity when the rig has no world pose).
Eigen::Isometry3d ViewWorldFromCam(const StereoRig& rig);

}  // namespace ecvgrasp
