// SPDX-License-Identifier: MIT
#include "core/sim/bullet_world.h"

#include <BulletCollision/CollisionDispatch/btManifoldResult.h>

#include <algorithm>
#include <cmath>
#include <mutex>

namespace ecvgrasp::internal {

namespace {

// Sets the friction of every new or refreshed contact point from its two leaf shapes.
bool OnContactAdded(btManifoldPoint& cp, const btCollisionObjectWrapper* w0, int, int,
                    const btCollisionObjectWrapper* w1, int, int) {
  const auto* m0 = static_cast<const ShapeMaterial*>(w0->getCollisionShape()->getUserPointer());
  const auto* m1 = static_cast<const ShapeMaterial*>(w1->getCollisionShape()->getUserPointer());
  if (m0 && m1) cp.m_combinedFriction = CombinedFriction(*m0, *m1);
  return true;
}

btScalar CombinedRestitution(const btCollisionObject*, const btCollisionObject*) { return 0; }

btScalar CombinedRolling(const btCollisionObject* a, const btCollisionObject* b) {
  return std::max(a->getRollingFriction(), b->getRollingFriction());
}

btScalar CombinedSpinning(const btCollisionObject* a, const btCollisionObject* b) {
  return std::max(a->getSpinningFriction(), b->getSpinningFriction());
}

// Bullet's combination rules are process-wide function pointers; they are set once, before
// the first world exists, and only read afterwards (safe with one world per thread).
void InstallCombiners() {
  static std::once_flag once;
  std::call_once(once, [] {
    gContactAddedCallback = &OnContactAdded;
    gCalculateCombinedRestitutionCallback = &CombinedRestitution;
    gCalculateCombinedRollingFrictionCallback = &CombinedRolling;
    gCalculateCombinedSpinningFrictionCallback = &CombinedSpinning;
  });
}

}  // namespace

bool IsHand(Material m) { return m == Material::kFingertip || m == Material::kHandPlastic; }

double CombinedFriction(const ShapeMaterial& a, const ShapeMaterial& b) {
  if (IsHand(a.material) != IsHand(b.material)) return a.friction * b.friction;
  return std::sqrt(a.friction * b.friction);
}

btVector3 ToBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
btQuaternion ToBt(const Eigen::Quaterniond& q) { return btQuaternion(q.x(), q.y(), q.z(), q.w()); }
btTransform ToBt(const Eigen::Isometry3d& t) {
  return btTransform(ToBt(Eigen::Quaterniond(t.rotation()).normalized()), ToBt(t.translation()));
}
Eigen::Vector3d ToEigen(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Isometry3d ToEigen(const btTransform& t) {
  const btQuaternion q = t.getRotation();
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).toRotationMatrix();
  out.translation() = ToEigen(t.getOrigin());
  return out;
}

BulletWorld::BulletWorld(const SimOptions& options) : options_(options) {
  InstallCombiners();
  config_ = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher_ = std::make_unique<btCollisionDispatcher>(config_.get());
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  solver_ = std::make_unique<btMultiBodyConstraintSolver>();
  world_ = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher_.get(), broadphase_.get(),
                                                      solver_.get(), config_.get());
  world_->setGravity(btVector3(0, 0, -options.gravity));
  btContactSolverInfo& info = world_->getSolverInfo();
  info.m_numIterations = options.solver_iterations;
  info.m_erp2 = options.contact_erp;
  info.m_globalCfm = 0;
  info.m_splitImpulse = 0;  // multibody contacts do not use split impulses; keep both alike
  // Fixed order (no SOLVER_RANDMIZE_ORDER), warm starting, two friction directions.
  info.m_solverMode = SOLVER_USE_WARMSTARTING | SOLVER_USE_2_FRICTION_DIRECTIONS |
                      SOLVER_CACHE_FRIENDLY | SOLVER_SIMD;
  info.m_leastSquaresResidualThreshold = 0;  // always run every iteration
  world_->getDispatchInfo().m_useContinuous = false;
}

BulletWorld::~BulletWorld() {
  // Take everything out of the world before deleting the world, then the world before the
  // objects (btCollisionWorld's destructor touches the objects still registered).
  for (auto it = constraints_.rbegin(); it != constraints_.rend(); ++it) {
    world_->removeMultiBodyConstraint(it->get());
  }
  for (auto it = multibodies_.rbegin(); it != multibodies_.rend(); ++it) {
    world_->removeMultiBody(it->get());
  }
  for (auto it = colliders_.rbegin(); it != colliders_.rend(); ++it) {
    world_->removeCollisionObject(it->get());
  }
  for (auto it = bodies_.rbegin(); it != bodies_.rend(); ++it) world_->removeRigidBody(it->get());
  world_.reset();
  solver_.reset();
  broadphase_.reset();
  dispatcher_.reset();
  config_.reset();
}

btCollisionShape* BulletWorld::Own(std::unique_ptr<btCollisionShape> shape) {
  shapes_.push_back(std::move(shape));
  return shapes_.back().get();
}

void BulletWorld::SetShapeMaterial(btCollisionShape* leaf, const ShapeMaterial& material) {
  materials_.push_back(std::make_unique<ShapeMaterial>(material));
  leaf->setUserPointer(materials_.back().get());
}

void BulletWorld::PrepareObject(btCollisionObject* object, Material kind, int index) const {
  object->setUserIndex(static_cast<int>(kind));
  object->setUserIndex2(index);
  object->setCollisionFlags(object->getCollisionFlags() |
                            btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);
  object->setFriction(0.5);  // unused: every contact's friction comes from its leaf shapes
  object->setRestitution(0);
  object->setRollingFriction(options_.rolling_friction);
  object->setSpinningFriction(options_.spinning_friction);
  // Deactivation off: sleeping would add a state that depends on history thresholds and has
  // been seen to miss wake-ups from multibody contacts.
  object->setActivationState(DISABLE_DEACTIVATION);
}

btRigidBody* BulletWorld::AddRigidBody(btCollisionShape* shape, double mass,
                                       const btVector3& local_inertia,
                                       const btTransform& world_from_body, Material kind, int index,
                                       int group, int mask) {
  btRigidBody::btRigidBodyConstructionInfo ci(mass, nullptr, shape, local_inertia);
  ci.m_startWorldTransform = world_from_body;
  auto body = std::make_unique<btRigidBody>(ci);
  PrepareObject(body.get(), kind, index);
  world_->addRigidBody(body.get(), group, mask);
  bodies_.push_back(std::move(body));
  return bodies_.back().get();
}

btMultiBody* BulletWorld::AddMultiBody(
    std::unique_ptr<btMultiBody> body,
    std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders, int group, int mask) {
  world_->addMultiBody(body.get());
  for (auto& c : colliders) {
    world_->addCollisionObject(c.get(), group, mask);
    colliders_.push_back(std::move(c));
  }
  multibodies_.push_back(std::move(body));
  return multibodies_.back().get();
}

btMultiBodyConstraint* BulletWorld::AddConstraint(std::unique_ptr<btMultiBodyConstraint> c) {
  world_->addMultiBodyConstraint(c.get());
  constraints_.push_back(std::move(c));
  return constraints_.back().get();
}

void BulletWorld::Step() {
  // maxSubSteps = 0: exactly one internal step of the given length, no interpolation.
  world_->stepSimulation(options_.time_step, 0, options_.time_step);
  ++steps_;
}

void BulletWorld::DetectContacts() {
  world_->updateAabbs();
  world_->performDiscreteCollisionDetection();
}

}  // namespace ecvgrasp::internal
