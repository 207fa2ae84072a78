// SPDX-License-Identifier: MIT
#include "core/hand/sdh2.h"

#include <algorithm>
#include <cmath>

namespace ecvgrasp {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

CollisionShape Box(const Vector3d& full_size, const Vector3d& centre) {
  CollisionShape s;
  s.kind = CollisionShape::Kind::kBox;
  s.half_extents = full_size / 2;
  s.link_from_shape = Eigen::Translation3d(centre) * Isometry3d::Identity();
  return s;
}

CollisionShape Cylinder(double radius, double height, const Vector3d& centre) {
  CollisionShape s;
  s.kind = CollisionShape::Kind::kCylinder;
  s.radius = radius;
  s.half_height = height / 2;
  s.link_from_shape = Eigen::Translation3d(centre) * Isometry3d::Identity();
  return s;
}

// Inertia of a solid shape of unit density about its own centre, in its own axes (kg m^2 per
// kg/m^3).
Matrix3d UnitDensityInertia(const CollisionShape& s) {
  const double v = s.Volume();
  Matrix3d i = Matrix3d::Zero();
  switch (s.kind) {
    case CollisionShape::Kind::kBox: {
      const Vector3d f = 2 * s.half_extents;
      i.diagonal() << v * (f.y() * f.y() + f.z() * f.z()) / 12,
          v * (f.x() * f.x() + f.z() * f.z()) / 12, v * (f.x() * f.x() + f.y() * f.y()) / 12;
      break;
    }
    case CollisionShape::Kind::kCylinder: {
      const double r2 = s.radius * s.radius, h = 2 * s.half_height;
      i.diagonal() << v * (3 * r2 + h * h) / 12, v * (3 * r2 + h * h) / 12, v * r2 / 2;
      break;
    }
    case CollisionShape::Kind::kCapsule: {
      const double r = s.radius, r2 = r * r, h = 2 * s.half_height;
      const double mc = kPi * r2 * h;              // cylinder part
      const double mh = 2.0 / 3.0 * kPi * r2 * r;  // one hemisphere
      const double axial = mc * r2 / 2 + 2 * mh * 0.4 * r2;
      const double transverse =
          mc * (h * h / 12 + r2 / 4) + 2 * mh * (0.4 * r2 + h * h / 4 + 3 * h * r / 8);
      i.diagonal() << transverse, transverse, axial;
      break;
    }
  }
  return i;
}

// Mass properties of a link of uniform density filling its shapes (overlaps counted twice,
// a small error for the palm's lobes that is irrelevant next to the mass figures' precision).
void SetMassProperties(LinkSpec& link, double mass) {
  link.mass = mass;
  double volume = 0;
  Vector3d moment = Vector3d::Zero();
  for (const CollisionShape& s : link.shapes) {
    volume += s.Volume();
    moment += s.Volume() * s.link_from_shape.translation();
  }
  link.com_in_link = moment / volume;
  const double density = mass / volume;
  Matrix3d inertia = Matrix3d::Zero();
  for (const CollisionShape& s : link.shapes) {
    const Matrix3d r = s.link_from_shape.linear();
    const Vector3d d = s.link_from_shape.translation() - link.com_in_link;
    const double m = density * s.Volume();
    inertia += density * r * UnitDensityInertia(s) * r.transpose() +
               m * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose());
  }
  link.inertia_at_com = inertia;
}

}  // namespace

double CollisionShape::Volume() const {
  switch (kind) {
    case Kind::kBox:
      return 8 * half_extents.prod();
    case Kind::kCylinder:
      return kPi * radius * radius * 2 * half_height;
    case Kind::kCapsule:
      return kPi * radius * radius * (2 * half_height + 4.0 / 3.0 * radius);
  }
  return 0;
}

bool CollisionShape::operator==(const CollisionShape& o) const {
  return kind == o.kind && half_extents == o.half_extents && radius == o.radius &&
         half_height == o.half_height && link_from_shape.matrix() == o.link_from_shape.matrix() &&
         friction == o.friction && fingertip == o.fingertip;
}

const char* ToString(CollisionShape::Kind k) {
  switch (k) {
    case CollisionShape::Kind::kBox:
      return "box";
    case CollisionShape::Kind::kCapsule:
      return "capsule";
    case CollisionShape::Kind::kCylinder:
      return "cylinder";
  }
  return "?";
}

std::ostream& operator<<(std::ostream& os, const CollisionShape& s) {
  os << ToString(s.kind) << "{";
  if (s.kind == CollisionShape::Kind::kBox) {
    os << "half_extents=" << s.half_extents.transpose();
  } else {
    os << "radius=" << s.radius << " half_height=" << s.half_height;
  }
  return os << " at " << s.link_from_shape.translation().transpose() << " friction=" << s.friction
            << (s.fingertip ? " fingertip" : "") << "}";
}

bool LinkSpec::operator==(const LinkSpec& o) const {
  return name == o.name && parent == o.parent && joint == o.joint && joint_scale == o.joint_scale &&
         finger == o.finger &&
         parent_from_link_at_zero.matrix() == o.parent_from_link_at_zero.matrix() &&
         axis == o.axis && mass == o.mass && com_in_link == o.com_in_link &&
         inertia_at_com == o.inertia_at_com && shapes == o.shapes;
}

std::ostream& operator<<(std::ostream& os, const LinkSpec& l) {
  return os << "Link{" << l.name << " parent=" << l.parent << " joint=" << l.joint
            << " scale=" << l.joint_scale << " finger=" << l.finger << " mass=" << l.mass
            << " shapes=" << l.shapes.size() << "}";
}

double HandModel::TotalMass() const {
  double m = 0;
  for (const LinkSpec& l : links) m += l.mass;
  return m;
}

JointVector HandModel::Clamp(const JointVector& q) const {
  JointVector c;
  for (int j = 0; j < sdh2::kJointCount; ++j) {
    c[j] = std::clamp(q[j], joints[j].lower, joints[j].upper);
  }
  return c;
}

bool HandModel::WithinLimits(const JointVector& q, double tolerance) const {
  for (int j = 0; j < sdh2::kJointCount; ++j) {
    if (!(q[j] >= joints[j].lower - tolerance && q[j] <= joints[j].upper + tolerance)) {
      return false;
    }
  }
  return true;
}

HandModel MakeSdh2() {
  using namespace sdh2;
  HandModel model;
  model.joints[kBaseRotation] = {"base_rotation", kRotationMin, kRotationMax, kRotationTorque,
                                 kRotationSpeed};
  const char* names[] = {"finger1", "finger2", "finger3"};
  const int proximal_joint[] = {kFinger1Proximal, kThumbProximal, kFinger3Proximal};
  for (int f = 0; f < kFingerCount; ++f) {
    const std::string n = names[f];
    model.joints[proximal_joint[f]] = {n + "_proximal", kFlexionMin, kFlexionMax, kProximalTorque,
                                       kFlexionSpeed};
    model.joints[proximal_joint[f] + 1] = {n + "_distal", kFlexionMin, kFlexionMax, kDistalTorque,
                                           kFlexionSpeed};
  }

  // Finger bases on the triangle: the thumb at -x, fingers 1 (+y) and 3 (-y) at +x.
  const double r = kFingerBaseRadius;
  const Eigen::Vector2d bases[] = {
      {r / 2, kFingerBaseSide / 2}, {-r, 0.0}, {r / 2, -kFingerBaseSide / 2}};
  const double yaw_at_zero[] = {kPi, 0.0, kPi};  // knuckle +x = closing direction
  const double rotation_sign[] = {1.0, 0.0, -1.0};

  LinkSpec palm;
  palm.name = "palm";
  for (const Eigen::Vector2d& b : bases) {
    palm.shapes.push_back(
        Cylinder(kPalmLobeRadius, kPalmHeight, Vector3d(b.x(), b.y(), -kPalmHeight / 2)));
  }
  palm.shapes.push_back(Cylinder(kPalmCentreRadius, kPalmHeight, Vector3d(0, 0, -kPalmHeight / 2)));
  SetMassProperties(palm, kPalmMass);
  model.links.push_back(palm);

  for (int f = 0; f < kFingerCount; ++f) {
    FingerSpec& spec = model.fingers[f];
    spec.number = f + 1;
    spec.base_xy = bases[f];
    spec.yaw_at_zero = yaw_at_zero[f];
    spec.rotation_sign = rotation_sign[f];
    spec.proximal_joint = proximal_joint[f];
    spec.distal_joint = proximal_joint[f] + 1;
    const std::string n = names[f];

    LinkSpec knuckle;
    knuckle.name = n + "_knuckle";
    knuckle.parent = 0;
    knuckle.finger = f + 1;
    knuckle.joint = rotation_sign[f] != 0 ? kBaseRotation : -1;
    knuckle.joint_scale = rotation_sign[f] != 0 ? rotation_sign[f] : 1.0;
    knuckle.parent_from_link_at_zero = Eigen::Translation3d(bases[f].x(), bases[f].y(), 0) *
                                       Eigen::AngleAxisd(yaw_at_zero[f], Vector3d::UnitZ());
    knuckle.axis = Vector3d::UnitZ();
    knuckle.shapes.push_back(
        Cylinder(kKnuckleRadius, kKnuckleHeight, Vector3d(0, 0, kKnuckleHeight / 2)));
    SetMassProperties(knuckle, kKnuckleMass);
    spec.knuckle_link = static_cast<int>(model.links.size());
    model.links.push_back(knuckle);

    LinkSpec proximal;
    proximal.name = n + "_proximal";
    proximal.parent = spec.knuckle_link;
    proximal.finger = f + 1;
    proximal.joint = spec.proximal_joint;
    proximal.parent_from_link_at_zero =
        Eigen::Translation3d(0, 0, kProximalAxisHeight) * Isometry3d::Identity();
    proximal.axis = Vector3d::UnitY();  // +angle tilts the link's +z towards +x (closing)
    proximal.shapes.push_back(Box(Vector3d(kProximalThickness, kLinkWidth, kProximalLength),
                                  Vector3d(0, 0, kProximalLength / 2)));
    SetMassProperties(proximal, kProximalMass);
    spec.proximal_link = static_cast<int>(model.links.size());
    model.links.push_back(proximal);

    LinkSpec distal;
    distal.name = n + "_distal";
    distal.parent = spec.proximal_link;
    distal.finger = f + 1;
    distal.joint = spec.distal_joint;
    distal.parent_from_link_at_zero =
        Eigen::Translation3d(0, 0, kProximalLength) * Isometry3d::Identity();
    distal.axis = Vector3d::UnitY();
    distal.shapes.push_back(Box(Vector3d(kDistalThickness, kLinkWidth, kDistalTaperStart),
                                Vector3d(0, 0, kDistalTaperStart / 2)));
    const double tip_length = kDistalLength - kDistalTaperStart;
    CollisionShape tip = Box(Vector3d(kDistalTipThickness, kLinkWidth, tip_length),
                             Vector3d(0, 0, kDistalTaperStart + tip_length / 2));
    tip.fingertip = true;
    tip.friction = kFingertipFriction;
    distal.shapes.push_back(tip);
    SetMassProperties(distal, kDistalMass);
    spec.distal_link = static_cast<int>(model.links.size());
    model.links.push_back(distal);
  }
  return model;
}

}  // namespace ecvgrasp
