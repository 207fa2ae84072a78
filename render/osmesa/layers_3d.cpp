// SPDX-License-Identifier: MIT
#include "render/osmesa/layers_3d.h"

#include <opencv2/core.hpp>

#include "core/geometry/colour.h"
#include "render/overlay/draw_util.h"

namespace ecvgrasp {
namespace {

Rgba Distinct(int i, float alpha = 1.0f) {
  const cv::Scalar c = DistinctColour(i);
  return RgbaFromBgr(c[0], c[1], c[2], alpha);
}

const Rgba kGrey(0.35f, 0.35f, 0.37f, 1.0f);
const Rgba kTableGrey(0.45f, 0.45f, 0.45f, 1.0f);
const Rgba kDark(0.03f, 0.03f, 0.03f, 1.0f);

}  // namespace

Eigen::Vector3f MeanColour(const MeshPart& part) {
  if (part.material.texture && !part.material.texture->empty()) {
    const cv::Scalar m = cv::mean(*part.material.texture);  // RGB order (scene.h)
    return {static_cast<float>(m[0]), static_cast<float>(m[1]), static_cast<float>(m[2])};
  }
  return part.material.albedo;
}

Rgba RgbaFromBgr(double b, double g, double r, float alpha) {
  return {SrgbToLinear(static_cast<float>(r / 255.0)), SrgbToLinear(static_cast<float>(g / 255.0)),
          SrgbToLinear(static_cast<float>(b / 255.0)), alpha};
}

void AddSceneGeometry(const Scene& scene, DrawList& draw, float alpha) {
  const TriangleStyle context{/*lit=*/true, /*context=*/true};
  const Eigen::Vector3f table = MeanColour(scene.table.part);
  draw.AddMesh(scene.table.part.mesh, Eigen::Isometry3d::Identity(),
               Rgba(table.x(), table.y(), table.z(), alpha), context);
  for (const SceneObject& o : scene.objects) {
    for (const MeshPart& part : o.parts) {
      const Eigen::Vector3f c = MeanColour(part);
      draw.AddMesh(part.mesh, o.world_from_object, Rgba(c.x(), c.y(), c.z(), alpha), context);
    }
  }
}

void AddSceneBackdrop(const Scene& scene, DrawList& draw) {
  const TriangleStyle context{/*lit=*/true, /*context=*/true};
  draw.AddMesh(scene.table.part.mesh, Eigen::Isometry3d::Identity(), Rgba(0.5f, 0.5f, 0.5f, 1),
               context, false);
  for (const SceneObject& o : scene.objects) {
    for (const MeshPart& part : o.parts) {
      draw.AddMesh(part.mesh, o.world_from_object, Rgba(0.3f, 0.3f, 0.31f, 1), context, false);
    }
  }
}

Layer3D SceneLayer3D(const Scene& scene) {
  Layer3D layer;
  layer.id = "3d-scene";
  layer.title = "True scene geometry";
  layer.branch = "scene (3D)";
  layer.caption =
      "The scene's objects and table as the renderer and the simulator know them, each in its "
      "mean colour.";
  layer.with_backdrop = false;
  AddSceneGeometry(scene, layer.draw);
  ExportNode table;
  table.name = "table";
  const Eigen::Vector3f t = MeanColour(scene.table.part);
  table.draw.AddMesh(scene.table.part.mesh, Eigen::Isometry3d::Identity(), Opaque(t));
  layer.export_parts.push_back(std::move(table));
  for (const SceneObject& o : scene.objects) {
    ExportNode node;
    node.name = o.name;
    node.parent_from_node = o.world_from_object;
    for (const MeshPart& part : o.parts) {
      node.draw.AddMesh(part.mesh, Eigen::Isometry3d::Identity(), Opaque(MeanColour(part)));
    }
    layer.export_parts.push_back(std::move(node));
  }
  long triangles = 0;
  for (const SceneObject& o : scene.objects) {
    for (const MeshPart& part : o.parts) triangles += static_cast<long>(part.mesh.triangles.size());
  }
  layer.counts = {{"objects", static_cast<long>(scene.objects.size())}, {"triangles", triangles}};
  return layer;
}

Eigen::AlignedBox3d SceneObjectBounds(const Scene& scene) {
  Eigen::AlignedBox3d box;
  for (const SceneObject& o : scene.objects) {
    for (const MeshPart& part : o.parts) {
      for (const Eigen::Vector3f& v : part.mesh.vertices) {
        box.extend(o.world_from_object * v.cast<double>());
      }
    }
  }
  return box;
}

std::vector<Layer3D> EdgeLayers3D(const EdgeBranchResult& edges,
                                  const Eigen::Isometry3d& world_from_cam) {
  std::vector<Layer3D> layers;
  const Eigen::Matrix3d rotation = world_from_cam.linear();
  {
    Layer3D layer;
    layer.id = "3d-segments";
    layer.title = "3D line segments";
    layer.branch = "edges (3D)";
    layer.caption =
        "Each matched primitive as a short 3D bar along its direction, in the colour of the "
        "contour it joined (grey: in no contour).";
    std::vector<int> contour_of(edges.segments.size(), -1);
    for (const Contour& c : edges.contours) {
      for (int s : c.segments) {
        if (s >= 0 && s < static_cast<int>(contour_of.size())) contour_of[s] = c.id.value;
      }
    }
    long in_contours = 0;
    for (size_t i = 0; i < edges.segments.size(); ++i) {
      const LineSegment3D& s = edges.segments[i];
      const Eigen::Vector3d p = world_from_cam * s.position;
      const Eigen::Vector3d half = 0.5 * s.length * (rotation * s.direction);
      const Rgba colour = contour_of[i] >= 0 ? Distinct(contour_of[i]) : kGrey;
      in_contours += contour_of[i] >= 0 ? 1 : 0;
      layer.draw.AddLine(p - half, p + half, colour, 3);
    }
    layer.counts = {{"segments", static_cast<long>(edges.segments.size())},
                    {"in contours", in_contours}};
    layers.push_back(std::move(layer));
  }
  auto add_contour = [&](DrawList& draw, const Contour& c, const Rgba& colour, float width) {
    std::vector<Eigen::Vector3d> points;
    for (const Eigen::Vector3d& p : c.polyline) points.push_back(world_from_cam * p);
    draw.AddPolyline(points, colour, width);
    if (!points.empty()) {
      const double r = 0.0025 * width / 3;
      draw.AddSphere(points.front(), r, colour, 4, 8);
      draw.AddSphere(points.back(), r, colour, 4, 8);
    }
  };
  {
    Layer3D layer;
    layer.id = "3d-contours";
    layer.title = "Contours";
    layer.branch = "edges (3D)";
    layer.caption = "Each contour's fitted 3D polyline in its own colour, balls at its two ends.";
    long points = 0;
    for (const Contour& c : edges.contours) {
      add_contour(layer.draw, c, Distinct(c.id.value), 3);
      points += static_cast<long>(c.polyline.size());
    }
    layer.counts = {{"contours", static_cast<long>(edges.contours.size())},
                    {"polyline points", points}};
    layers.push_back(std::move(layer));
  }
  {
    Layer3D layer;
    layer.id = "3d-contour-pairs";
    layer.title = "Coplanar co-coloured contour pairs";
    layer.branch = "edges (3D)";
    layer.caption =
        "Contours that pair up, each drawn once in its own colour, and a thin line joining the "
        "centres of every pair in the pair's colour; contours paired only on the table plane "
        "thin and grey.";
    const int n = static_cast<int>(edges.contours.size());
    std::vector<const Contour*> by_id(edges.contours.size(), nullptr);
    for (const Contour& c : edges.contours) {
      if (c.id.value >= 0 && c.id.value < n) by_id[c.id.value] = &c;
    }
    // 0: in no pair, 1: only in table pairs, 2: in an object pair.
    std::vector<int> role(edges.contours.size(), 0);
    int k = 0;
    long on_table = 0;
    for (const ContourPair& p : edges.contour_pairs) {
      if (p.a.value < 0 || p.a.value >= n || p.b.value < 0 || p.b.value >= n) continue;
      const Contour* a = by_id[p.a.value];
      const Contour* b = by_id[p.b.value];
      if (!a || !b) continue;
      const int r = p.on_table ? 1 : 2;
      role[p.a.value] = std::max(role[p.a.value], r);
      role[p.b.value] = std::max(role[p.b.value], r);
      if (p.on_table) {
        ++on_table;
        continue;
      }
      layer.draw.AddLine(world_from_cam * a->centre, world_from_cam * b->centre, Distinct(k++), 1);
    }
    for (int i = 0; i < n; ++i) {
      if (role[i] == 0 || !by_id[i]) continue;
      add_contour(layer.draw, *by_id[i], role[i] == 2 ? Distinct(i) : kGrey, role[i] == 2 ? 3 : 1);
    }
    layer.counts = {{"pairs", static_cast<long>(edges.contour_pairs.size())},
                    {"on the table", on_table}};
    layers.push_back(std::move(layer));
  }
  return layers;
}

std::vector<Layer3D> TextureLayers3D(const TextureBranchResult& texture,
                                     const Eigen::Isometry3d& world_from_cam, double fx) {
  std::vector<Layer3D> layers;
  const Eigen::Matrix3d rotation = world_from_cam.linear();
  const TriangleStyle feature{/*lit=*/true, /*context=*/false};
  {
    Layer3D layer;
    layer.id = "3d-texlets";
    layer.title = "3D texlets";
    layer.branch = "texture (3D)";
    layer.caption =
        "Each texlet as a disc of its cell's size on its fitted plane, in its mean colour "
        "(on the table: dimmed).";
    long on_table = 0;
    for (const Texlet& t : texture.texlets) {
      // The hex cell's inscribed radius back-projected at the texlet's depth.
      const double radius = 0.87 * texture.grid.radius * std::max(t.position.z(), 0.0) / fx;
      Rgba colour = Opaque(t.colour);
      if (t.on_table) {
        ++on_table;
        colour.head<3>() = 0.5f * colour.head<3>() + Eigen::Vector3f::Constant(0.2f);
      }
      layer.draw.AddDisc(world_from_cam * t.position, rotation * t.normal, radius, colour, 6,
                         feature);
    }
    layer.counts = {{"texlets", static_cast<long>(texture.texlets.size())}, {"on table", on_table}};
    layers.push_back(std::move(layer));
  }
  // Outlines keep neighbouring rectangles apart; on the table a lighter one keeps it calm.
  auto add_surfling = [&](DrawList& draw, const Surfling& s, const Rgba& colour) {
    const Eigen::Vector3d c = world_from_cam * s.centre;
    const Eigen::Vector3d u = 0.5 * s.length * (rotation * s.major_axis);
    const Eigen::Vector3d v = 0.5 * s.width * (rotation * s.minor_axis());
    draw.AddRectangle(c, u, v, colour, feature);
    draw.AddPolyline({c - u - v, c + u - v, c + u + v, c - u + v}, s.on_table ? kGrey : kDark, 1,
                     /*closed=*/true);
  };
  {
    Layer3D layer;
    layer.id = "3d-surflings";
    layer.title = "Surflings";
    layer.branch = "texture (3D)";
    layer.caption = "Each surfling as its fitted rectangle (length x width) in its mean colour.";
    for (const Surfling& s : texture.surflings) add_surfling(layer.draw, s, Opaque(s.colour));
    layer.counts = {{"surflings", static_cast<long>(texture.surflings.size())}};
    layers.push_back(std::move(layer));
  }
  {
    Layer3D layer;
    layer.id = "3d-surfaces";
    layer.title = "Surfaces and boundaries";
    layer.branch = "texture (3D)";
    layer.caption =
        "Surflings in the colour of their surface (the table grey); arrows: outward directions of "
        "boundary surflings (red; grey on the table); yellow balls: corners.";
    long boundary = 0, corners = 0;
    for (const Surfling& s : texture.surflings) {
      const bool known =
          s.surface.valid() && s.surface.value < static_cast<int>(texture.surfaces.size());
      const bool table = known && texture.surfaces[s.surface.value].is_table;
      add_surfling(layer.draw, s, table ? kTableGrey : known ? Distinct(s.surface.value) : kGrey);
      if (!s.boundary) continue;
      ++boundary;
      const double arrow = std::max(0.6 * std::max(s.length, s.width), 0.008);  // m
      const Eigen::Vector3d c = world_from_cam * s.centre;
      const Rgba colour = s.on_table ? kGrey : Rgba(0.9f, 0.05f, 0.05f, 1.0f);
      layer.draw.AddArrow(c, c + arrow * (rotation * s.boundary_direction), colour, 2);
      if (s.corner) {
        ++corners;
        layer.draw.AddSphere(c, 0.003, Rgba(1.0f, 0.85f, 0.0f, 1.0f), 6, 10, feature);
      }
    }
    layer.counts = {{"surfaces", static_cast<long>(texture.surfaces.size())},
                    {"boundary surflings", boundary},
                    {"corners", corners}};
    layers.push_back(std::move(layer));
  }
  return layers;
}

void AddContact(DrawList& draw, const Eigen::Vector3d& point_in_world,
                const Eigen::Vector3d& inward_normal_in_world, double mu, const Rgba& colour,
                double size) {
  const Eigen::Vector3d n = inward_normal_in_world.normalized();
  draw.AddSphere(point_in_world, 0.12 * size, colour, 8, 14);
  // The normal arrow arrives at the contact from outside, as the finger pushes.
  draw.AddArrow(point_in_world - size * n, point_in_world, colour, 2.5, 0.3);
  // The friction cone: forces within atan(mu) of the inward normal, apex at the contact.
  Rgba cone = colour;
  cone.w() = 0.3f;
  draw.AddCone(point_in_world, n, 0.8 * size, std::atan(std::max(mu, 0.0)), cone, true, 24);
}

}  // namespace ecvgrasp
