// SPDX-License-Identifier: MIT
// The supporting table plane: from the calibration when it is known, else by RANSAC on the 3D
// texlets; features on or below it are flagged (kept for display, never grasped).
#pragma once

#include <Eigen/Core>
#include <ostream>
#include <vector>

#include "core/common/options.h"
#include "core/geometry/camera.h"
#include "core/texture/surface.h"
#include "core/texture/surfling.h"
#include "core/texture/texlet.h"

namespace ecvgrasp {

struct TableOptions {
  bool use_calibration = true;            // take rig.table_plane_in_cam when the calibration has it
  double on_table_tolerance = 0.01;       // m: at most this far above the plane counts as on it
  int ransac_iterations = 500;            // plane hypotheses from 3 random texlets
  double ransac_inlier_distance = 0.005;  // m: texlet-to-plane distance of an inlier
  double ransac_max_angle_deg = 20.0;     // deg: texlet normal vs plane normal of an inlier
  double min_inlier_fraction = 0.1;       // of all texlets; fewer inliers: no table found
  double is_table_max_angle_deg = 15.0;   // deg: surface normal vs table normal for is_table
  int seed = 1;                           // std::mt19937 seed for RANSAC

  template <class V>
  void Visit(V&& v) {
    v("use_calibration", use_calibration, "use the calibration's table plane when given");
    v("on_table_tolerance", on_table_tolerance,
      "m: height above the plane still on it; in [0, inf)");
    v("ransac_iterations", ransac_iterations, "hypotheses: RANSAC hypotheses; in [1, inf)");
    v("ransac_inlier_distance", ransac_inlier_distance, "m: RANSAC inlier distance; in (0, inf)");
    v("ransac_max_angle_deg", ransac_max_angle_deg,
      "deg: RANSAC inlier normal tolerance; in (0, 180]");
    v("min_inlier_fraction", min_inlier_fraction,
      "fraction: of texlets needed for a table; in [0, 1]");
    v("is_table_max_angle_deg", is_table_max_angle_deg,
      "deg: table surface normal tolerance; in (0, 180]");
    v("seed", seed, "RANSAC seed");
  }
  void Check() const;  // throws InputError("--set", "table.<field>", ...)
};

struct TablePlane {
  enum class Source { kNone, kCalibration, kRansac };
  Source source = Source::kNone;
  // n.x + d = 0 in the left camera frame, |n| = 1, n pointing to the camera's side; zero when
  // no table was found.
  Eigen::Vector4d plane_in_cam = Eigen::Vector4d::Zero();
  int inliers = 0;  // RANSAC inlier texlets (kRansac only)

  bool found() const { return source != Source::kNone; }
  bool operator==(const TablePlane& o) const {
    return source == o.source && plane_in_cam == o.plane_in_cam && inliers == o.inliers;
  }
};
std::ostream& operator<<(std::ostream& os, const TablePlane& t);
const char* ToString(TablePlane::Source s);

TablePlane FindTablePlane(const std::vector<Texlet>& texlets, const StereoRig& rig,
                          const TableOptions& options);

// Sets on_table of texlets, surflings and surfaces, and is_table of surfaces.
void FlagOnTable(const TablePlane& table, const TableOptions& options, std::vector<Texlet>& texlets,
                 std::vector<Surfling>& surflings, std::vector<Surface>& surfaces);

}  // namespace ecvgrasp
