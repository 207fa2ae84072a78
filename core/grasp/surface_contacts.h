// SPDX-License-Identifier: MIT
// Contacts from boundary surflings (DESIGN section 6, the paper's "contact points
// extraction"): a plane is fitted through a surface's boundary surflings, positions and
// directions are projected onto it, and every non-corner boundary surfling gives a contact at
// its outer edge, pushing against its outward direction, with a region as long as the
// surfling's extent along the boundary. A strip one surfling wide gives a contact on each
// side.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/texture/ids.h"
#include "core/texture/surface.h"
#include "core/texture/surfling.h"

namespace ecvgrasp {

struct SurfaceContactOptions {
  bool skip_corners = true;  // corner boundary surflings give no contact
  bool strips = true;        // one-surfling-wide strips give contacts on both sides
  // A contact's normal from the local boundary line: perpendicular, in the plane, to the
  // principal axis of its own and its neighbours' boundary points (the neighbours: other
  // contacts of the surface within `refine_radius` whose normals agree within 35 deg). A
  // surfling's own direction comes from few texlets; the boundary line from several surflings.
  bool refine_normals = true;
  double refine_radius = 0.035;  // m

  template <class V>
  void Visit(V&& v) {
    v("skip_corners", skip_corners, "corner boundary surflings give no contact");
    v("strip_contacts", strips, "one-surfling-wide strips give contacts on both sides");
    v("refine_normals", refine_normals, "contact normals from the local boundary line");
    v("refine_radius", refine_radius, "m: neighbourhood of the boundary line fit; in (0, 0.2]");
  }
  void Check(const char* stage) const;  // throws InputError("--set", "<stage>.<field>", ...)
};

struct SurfaceContact {
  SurflingId surfling;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   // m, on the fitted plane
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // unit, in the plane, pushing inwards
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();    // unit, in the plane, along the boundary
  double half_length = 0;                            // m, region to each side along `axis`
  bool far_side = false;                             // the second contact of a strip surfling
  double confidence = 0;                             // the surfling's
};

struct SurfaceContacts {
  SurfaceId surface;
  // The plane fitted through the boundary surflings (the surface's own plane when they are
  // too few or collinear): a point on it and its unit normal towards the camera.
  Eigen::Vector3d plane_point = Eigen::Vector3d::Zero();
  Eigen::Vector3d plane_normal = Eigen::Vector3d::Zero();
  std::vector<SurfaceContact> contacts;  // in boundary-surfling id order
  double area = 0;                       // m^2, the member surflings' length x width summed
};

// Contacts of one surface (on-table surflings give none).
SurfaceContacts ExtractSurfaceContacts(const Surface& surface,
                                       const std::vector<Surfling>& surflings,
                                       const SurfaceContactOptions& options);

}  // namespace ecvgrasp
