// SPDX-License-Identifier: MIT
#include "core/scene/scene_warnings.h"

#include <fmt/format.h>

#include <algorithm>
#include <limits>

namespace ecvgrasp {
namespace {

struct WorldBounds {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
};

// Bounds of the tessellation in the object frame (before placement): the mesh's own size.
Eigen::Vector3d ObjectSize(const SceneObject& o) {
  WorldBounds b;
  for (const MeshPart& part : o.parts) {
    for (const Eigen::Vector3f& v : part.mesh.vertices) {
      b.lo = b.lo.cwiseMin(v.cast<double>());
      b.hi = b.hi.cwiseMax(v.cast<double>());
    }
  }
  return (b.hi - b.lo).cwiseMax(0.0);
}

WorldBounds PlacedBounds(const SceneObject& o) {
  WorldBounds b;
  for (const MeshPart& part : o.parts) {
    for (const Eigen::Vector3f& v : part.mesh.vertices) {
      const Eigen::Vector3d w = o.world_from_object * v.cast<double>();
      b.lo = b.lo.cwiseMin(w);
      b.hi = b.hi.cwiseMax(w);
    }
  }
  return b;
}

// Whether any vertex of the object projects into the left or the right image.
bool SeenByACamera(const Scene& scene, const SceneObject& o) {
  if (!scene.rig.world_from_cam) return true;
  const Eigen::Isometry3d cam_from_object =
      scene.rig.world_from_cam->inverse() * o.world_from_object;
  const PinholeCamera& cam = scene.rig.camera;
  for (const MeshPart& part : o.parts) {
    for (const Eigen::Vector3f& v : part.mesh.vertices) {
      const Eigen::Vector3d p = cam_from_object * v.cast<double>();
      if (p.z() <= 1e-6) continue;
      const Eigen::Vector2d l = cam.Project(p), r = scene.rig.ProjectRight(p);
      if (cam.Contains(l.x(), l.y()) || cam.Contains(r.x(), r.y())) return true;
    }
  }
  return false;
}

bool HasTexture(const SceneObject& o) {
  return std::any_of(o.parts.begin(), o.parts.end(), [](const MeshPart& p) {
    return p.material.texture != nullptr || !p.mesh.colours.empty();
  });
}

std::string Cm(const Eigen::Vector3d& size) {
  return fmt::format("{:.1f} x {:.1f} x {:.1f} cm", size.x() * 100, size.y() * 100, size.z() * 100);
}

}  // namespace

std::vector<std::string> SceneWarnings(const Scene& scene) {
  std::vector<std::string> out;
  const Eigen::Vector2d half_table = scene.table.size / 2;
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    const std::string who = fmt::format("objects[{}] '{}'", i, o.name);
    if (o.parts.empty()) continue;
    if (!SeenByACamera(scene, o)) {
      out.push_back(who + " is not visible in either camera image");
    }
    const WorldBounds b = PlacedBounds(o);
    const Eigen::Vector2d extent = (b.hi - b.lo).head<2>();
    if (extent.x() > scene.table.size.x() || extent.y() > scene.table.size.y()) {
      out.push_back(
          fmt::format("{} ({:.1f} x {:.1f} cm on the table) is larger than the table "
                      "({:.1f} x {:.1f} cm)",
                      who, extent.x() * 100, extent.y() * 100, scene.table.size.x() * 100,
                      scene.table.size.y() * 100));
    } else if ((b.lo.head<2>().array() < -half_table.array()).any() ||
               (b.hi.head<2>().array() > half_table.array()).any()) {
      out.push_back(who + " hangs over the edge of the table");
    }
    if (o.shape.kind == Shape::Kind::kMesh) {
      const Eigen::Vector3d size = ObjectSize(o);
      if (size.maxCoeff() < 0.01 || size.maxCoeff() > 1.0) {
        out.push_back(
            fmt::format("{}: the mesh is {} after scaling by {} (expected 1 cm to 1 m; "
                        "check the model's \"scale\")",
                        who, Cm(size), o.shape.scale));
      }
      if (!HasTexture(o)) {
        out.push_back(who +
                      ": the mesh has no texture or vertex colours, so stereo will find little "
                      "texture on it (give the model an image texture or a procedural one)");
      }
    }
  }
  return out;
}

}  // namespace ecvgrasp
