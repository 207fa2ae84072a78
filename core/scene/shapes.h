// SPDX-License-Identifier: MIT
// Tessellation of the exact shapes (scene.h, object frames as documented there) into textured
// triangle meshes: flat-shaded boxes, cylinders and smooth surfaces of revolution, all with
// texture coordinates laid out so that a label reads upright from outside on the sides.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/scene/scene.h"

namespace ecvgrasp {

// One separately textured piece of a shape: its mesh and the physical size (m) that its
// texture's [0,1]^2 UV square covers, so a texture can be baked at a fixed texel density.
struct ShapePart {
  std::string name;  // box: "+x" "-x" "+y" "-y" "+z" "-z"; round shapes: "side" "top" "bottom"
                     // and, for open vessels, "inside"
  TriangleMesh mesh;
  Eigen::Vector2d texture_size{0.1, 0.1};  // m, along u and v
};

// Box centred at the origin with full extents `size` (m): 6 faces of 4 vertices (24 in all)
// with flat outward normals. On the side faces the texture's top row is at +z and u runs to
// the right seen from outside; the top face reads upright looking down with +y up.
std::vector<ShapePart> TessellateBox(const Eigen::Vector3d& size);

// Cylinder with axis along z, centred (z in +-height/2). `segments` quads around the side,
// smooth radial normals; flat caps. The side texture wraps once around, top row at +z.
std::vector<ShapePart> TessellateCylinder(double radius, double height, int segments);

// Surface of revolution about z from a (radius, z) profile, bottom to top (z non-decreasing,
// radius >= 0). Normals are smooth along the profile except at creases sharper than
// `crease_deg`. A bottom cap closes a non-zero first radius and a top cap a non-zero last
// radius unless `open_top`; an open vessel with `wall` > 0 gets an inside surface offset
// radially by `wall`, an inner floor at z0 + wall and a rim, so it looks like a real cup.
std::vector<ShapePart> TessellateRevolution(const std::vector<Eigen::Vector2d>& profile,
                                            int segments, bool open_top, double wall,
                                            double crease_deg = 40.0);

// One line for people: "box 6.0 x 9.0 x 20.0 cm", "cylinder r 3.3 cm, h 12.0 cm",
// "revolution, 7 profile points, 8.0 cm tall, open top", "mesh carton.obj x 0.001".
std::string DescribeShape(const Shape& shape);

}  // namespace ecvgrasp
