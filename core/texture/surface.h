// SPDX-License-Identifier: MIT
// Surfaces: connected components of neighbouring surflings whose positions and orientations
// are compatible (colour plays no part), and their boundary surflings with in-plane outward
// directions and corners.
#pragma once

#include <Eigen/Core>
#include <ostream>
#include <vector>

#include "core/common/options.h"
#include "core/geometry/camera.h"
#include "core/texture/ids.h"
#include "core/texture/surfling.h"
#include "core/texture/texlet.h"

namespace ecvgrasp {

struct SurfaceOptions {
  double max_normal_angle_deg = 35.0;  // deg between neighbouring surflings' normals
  // Each surfling's centre within this many grid spacings (3D, at its depth) of the other's
  // plane, both ways.
  double max_plane_distance_spacings = 1.0;
  // Step between the two tangent planes where the surflings meet (at the midpoint of their
  // centres), in grid spacings. A smooth curved surface has none (the planes cross there);
  // two touching faces that are parallel but offset (boxes of different depths side by side)
  // do.
  double max_step_spacings = 0.25;
  double corner_angle_deg = 40.0;  // deg: boundary direction turn that marks a corner
  // Each link test allows, on top of its threshold, this many standard deviations of the two
  // surflings' own noise (centre_sigma, normal_sigma), in quadrature, as texlets'
  // link_noise_sigmas does (issue 11). 0 = the thresholds alone, the default: on the scale
  // suite 2 makes the 2.5 m board one surface (94.6% of its texlets) and the table at 2 m, but
  // also joins box faces with the table at 640x480 (surfaces straddling a fold).
  double noise_sigmas = 0.0;

  template <class V>
  void Visit(V&& v) {
    v("max_normal_angle_deg", max_normal_angle_deg,
      "deg: max normal angle of linked surflings; in (0, 180]");
    v("max_plane_distance_spacings", max_plane_distance_spacings,
      "grid spacings: max point-to-plane distance of linked surflings; in (0, inf)");
    v("max_step_spacings", max_step_spacings,
      "grid spacings: max offset between linked surflings' planes where they meet; in (0, inf)");
    v("corner_angle_deg", corner_angle_deg, "deg: boundary turn that marks a corner; in (0, 180]");
    v("noise_sigmas", noise_sigmas,
      "sigmas: the surflings' own position and normal noise allowed on top of each link "
      "threshold, in quadrature (0 = off); in [0, inf)");
  }
  void Check() const;  // throws InputError("--set", "surfaces.<field>", ...)
};

struct Surface {
  SurfaceId id;
  std::vector<SurflingId> surflings;           // members, ascending
  std::vector<SurflingId> boundary_surflings;  // members flagged boundary, ascending
  int texlet_count = 0;
  // Least-squares plane through the member texlets (a curved surface's plane is only a
  // summary): centroid (m), unit normal towards the camera, RMS distance (m).
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = -Eigen::Vector3d::UnitZ();
  double plane_rms = 0;
  bool on_table = false;  // most of its surflings lie on or below the table plane
  bool is_table = false;  // it is the table itself (on the table plane and parallel to it)

  bool operator==(const Surface& o) const;
};
std::ostream& operator<<(std::ostream& os, const Surface& s);

// Surfling pairs that touch: a texlet 3D link joins them, directly or through one texlet that
// belongs to no surfling. Pairs (a < b), sorted.
std::vector<std::pair<SurflingId, SurflingId>> NeighbouringSurflings(
    const std::vector<Texlet>& texlets);

// What a link between two neighbouring surflings is decided on, in the options' units; each is
// what exceeds the pair's noise allowance (noise_sigmas, removed in quadrature: BeyondNoise),
// so a link is cut exactly when a measure is above its option.
struct SurflingLinkMeasure {
  double angle_deg = 0;  // between the normals
  // The larger of each centre's distance to the other's plane, in grid spacings at that centre.
  double plane_distance_spacings = 0;
  double step_spacings = 0;  // plane offset where they meet / grid spacing there
};
// The tests in the order they are applied; the link is cut by the first that fails.
enum class SurflingLinkTest { kPass, kNormalAngle, kPlaneDistance, kStep };
// The one decision BuildSurfaces joins surflings by.
SurflingLinkTest TestSurflingLink(const Surfling& a, const Surfling& b, const HexGrid& grid,
                                  const StereoRig& rig, const SurfaceOptions& options,
                                  SurflingLinkMeasure* measure = nullptr);

// Groups surflings into surfaces and sets each surfling's surface, boundary flag, direction,
// boundary point and corner flag.
std::vector<Surface> BuildSurfaces(const std::vector<Texlet>& texlets,
                                   std::vector<Surfling>& surflings, const HexGrid& grid,
                                   const StereoRig& rig, const SurfaceOptions& options);

}  // namespace ecvgrasp
