// SPDX-License-Identifier: MIT
#include "core/sim/scene_physics.h"

#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <LinearMath/btConvexHullComputer.h>

#include "core/sim/scene_bodies.h"

namespace ecvgrasp {

SimSceneModel MakeSimSceneModel(const Scene& scene, const SimOptions& options) {
  SimSceneModel model;
  model.name = scene.name;
  model.table_size = scene.table.size;
  model.table_thickness = scene.table.thickness;
  model.table_friction = scene.table.friction;
  CollisionGeometryOptions geometry_options;
  geometry_options.round_segments = options.round_segments;
  for (const SceneObject& o : scene.objects) {
    SimObjectModel m;
    m.name = o.name;
    m.geometry = MakeCollisionGeometry(o, geometry_options);
    m.mass = o.mass;
    m.friction = o.friction;
    m.world_from_object = o.world_from_object;
    model.objects.push_back(std::move(m));
  }
  return model;
}

namespace internal {

namespace {

// A convex hull shape whose surface, margin included, is the true hull: the points are the
// hull shrunk by the margin (Bullet adds the margin outside a hull's points).
std::unique_ptr<btConvexHullShape> HullShape(const std::vector<Eigen::Vector3d>& points,
                                             double margin) {
  std::vector<double> coords;
  for (const Eigen::Vector3d& p : points) coords.insert(coords.end(), {p.x(), p.y(), p.z()});
  btConvexHullComputer hull;
  // shrinkClamp: never shrink a thin piece by more than a quarter of its smallest extent.
  const double used = hull.compute(coords.data(), 3 * sizeof(double),
                                   static_cast<int>(points.size()), margin, 0.25);
  auto shape = std::make_unique<btConvexHullShape>();
  for (int i = 0; i < hull.vertices.size(); ++i) shape->addPoint(hull.vertices[i], false);
  shape->recalcLocalAabb();
  shape->setMargin(used > 0 ? used : 0);
  return shape;
}

}  // namespace

Eigen::Isometry3d SceneBodies::WorldFromObject(size_t i) const {
  return ToEigen(objects[i]->getWorldTransform()) * body_from_object[i];
}

int SceneBodies::ObjectIndex(const btCollisionObject* o) const {
  if (o->getUserIndex() != static_cast<int>(Material::kObject)) return -1;
  return o->getUserIndex2();
}

SceneBodies AddSceneBodies(BulletWorld& world, const SimSceneModel& model) {
  const double margin = world.options().margin;
  SceneBodies out;
  {
    const btVector3 half(model.table_size.x() / 2, model.table_size.y() / 2,
                         model.table_thickness / 2);
    auto box = std::make_unique<btBoxShape>(half);
    box->setMargin(margin);
    world.SetShapeMaterial(box.get(), {Material::kTable, model.table_friction});
    btTransform t = btTransform::getIdentity();
    t.setOrigin(btVector3(0, 0, -model.table_thickness / 2));
    out.table = world.AddRigidBody(world.Own(std::move(box)), 0, btVector3(0, 0, 0), t,
                                   Material::kTable, -1, kGroupStatic, kMaskStatic);
  }
  for (size_t i = 0; i < model.objects.size(); ++i) {
    const SimObjectModel& o = model.objects[i];
    const CollisionGeometry& g = o.geometry;
    Eigen::Isometry3d object_from_body = Eigen::Isometry3d::Identity();
    object_from_body.linear() = g.mass.object_from_principal;
    object_from_body.translation() = g.mass.centre_of_mass;
    const Eigen::Isometry3d body_from_object = object_from_body.inverse();
    const ShapeMaterial material{Material::kObject, o.friction};
    std::unique_ptr<btCollisionShape> shape;
    switch (g.kind) {
      case CollisionGeometry::Kind::kBox: {
        shape = std::make_unique<btBoxShape>(ToBt(g.box_half_extents));
        shape->setMargin(margin);  // box and cylinder margins are inside the true extents
        world.SetShapeMaterial(shape.get(), material);
        break;
      }
      case CollisionGeometry::Kind::kCylinder: {
        shape = std::make_unique<btCylinderShapeZ>(btVector3(g.radius, g.radius, g.half_height));
        shape->setMargin(margin);
        world.SetShapeMaterial(shape.get(), material);
        break;
      }
      case CollisionGeometry::Kind::kConvexPieces: {
        auto compound = std::make_unique<btCompoundShape>(true, static_cast<int>(g.pieces.size()));
        const btTransform child = ToBt(body_from_object);
        for (const auto& piece : g.pieces) {
          btCollisionShape* hull = world.Own(HullShape(piece, margin));
          world.SetShapeMaterial(hull, material);
          compound->addChildShape(child, hull);
        }
        shape = std::move(compound);
        break;
      }
    }
    // Box and cylinder frames are their principal frames at the centre of mass already.
    const btVector3 inertia = ToBt(o.mass * g.mass.unit_inertia);
    btRigidBody* body = world.AddRigidBody(
        world.Own(std::move(shape)), o.mass, inertia, ToBt(o.world_from_object * object_from_body),
        Material::kObject, static_cast<int>(i), kGroupObject, kMaskObject);
    out.objects.push_back(body);
    out.body_from_object.push_back(body_from_object);
  }
  return out;
}

}  // namespace internal
}  // namespace ecvgrasp
