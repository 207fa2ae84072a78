// SPDX-License-Identifier: MIT
// The Schunk SDH-2 three-finger hand: every number in one place with its source, the joint
// order and the hand frame of DESIGN section 7, and a read-only model (links, joints, masses,
// collision shapes at real sizes) that kinematics, the Bullet trials and the renderers share.
//
// Sources, cited by tag next to each number:
//   [SDHLib] SCHUNK SDHLibrary-C++, sdh.cpp / sdh.h: kinematic constants d = 66, l1 = 86.5,
//            l2 = 68.5, h = 17 (mm), axis limits, default and maximum axis velocities.
//   [ROS]    the ROS schunk_description SDH-2 model (URDF): link boxes, masses.
//   [RWS]    RobWorkSim's SDH2 device: link geometry, masses, joint torques, material friction.
//   [DESIGN] /work/shared/DESIGN.md section 7, which collects the above; where the sources
//            disagree it says which one we use.
//
// Hand frame (every grasp file uses it): origin at the centre of the palm surface; +z out of
// the palm towards the fingertips (the approach direction); +x from the thumb towards the two
// opposing fingers (the closing direction of a two-finger grasp); y = z x x.
// Fingers are numbered 1-3 with finger 2 the thumb (SDHLibrary numbers them 0-2, thumb 1).
// Finger 1 sits at +y, finger 3 at -y, the thumb at -x.
//
// Joint order everywhere (pre-shapes, recorded frames; radians), SDHLibrary's axis numbering:
//   0 coupled base rotation of fingers 1 and 3 (opposite senses), 1-2 finger 1 proximal/distal,
//   3-4 finger 2 (thumb, no rotation) proximal/distal, 5-6 finger 3 proximal/distal.
// Positive proximal/distal angles close the finger (bend it towards the hand's centre line).
// Base rotation 0 puts fingers 1 and 3 side by side facing the thumb (a parallel gripper);
// 60 deg points all three fingers at the palm centre; 90 deg makes fingers 1 and 3 face
// each other.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <ostream>
#include <string>
#include <vector>

#include "core/common/units.h"

namespace ecvgrasp {
namespace sdh2 {

// ---- Kinematics [SDHLib sdh.cpp; DESIGN] ----
inline constexpr double kFingerBaseSide = 0.066;  // m, d: side of the finger-base triangle
// m, radius of the circle through the finger bases: d / sqrt(3) = 38.105 mm
inline constexpr double kFingerBaseRadius = kFingerBaseSide / 1.7320508075688772;
inline constexpr double kProximalAxisHeight = 0.017;  // m, h: proximal axes above the palm
inline constexpr double kProximalLength = 0.0865;     // m, l1: proximal axis to distal axis
inline constexpr double kDistalLength = 0.0685;       // m, l2: distal axis to the fingertip

// ---- Joint limits [SDHLib axis limits; DESIGN] ----
inline constexpr double kRotationMin = 0.0;               // rad
inline constexpr double kRotationMax = 90.0 * kDegToRad;  // rad
inline constexpr double kFlexionMin = -90.0 * kDegToRad;  // rad, proximal and distal
inline constexpr double kFlexionMax = 90.0 * kDegToRad;   // rad, proximal and distal
// ---- Torque and speed [RWS joint torques; SDHLib velocities; DESIGN] ----
inline constexpr double kRotationTorque = 2.1;              // N m
inline constexpr double kProximalTorque = 2.1;              // N m
inline constexpr double kDistalTorque = 1.4;                // N m
inline constexpr double kFlexionSpeed = 100.0 * kDegToRad;  // rad/s, proximal and distal
// rad/s. Sources differ: SDHLibrary's default 80 deg/s, RobWorkSim 28 deg/s. We use
// SDHLibrary's, the figure of the real controller.
inline constexpr double kRotationSpeed = 80.0 * kDegToRad;

// ---- Masses [ROS, RWS; DESIGN: sum 1.95 kg] ----
inline constexpr double kPalmMass = 1.03;       // kg
inline constexpr double kKnuckleMass = 0.047;   // kg, each of three
inline constexpr double kProximalMass = 0.167;  // kg, each of three
inline constexpr double kDistalMass = 0.093;    // kg, each of three

// ---- Sizes of the collision shapes [ROS, RWS; DESIGN] ----
// Palm: a three-lobed housing 113 x 122 mm across and 74 mm tall below the palm surface,
// modelled as one cylinder (lobe) under each finger base plus a central cylinder. With
// lobes of radius 28 mm the extents are 2 * 28 + 1.5 * 38.1 = 113 mm along x and
// 2 * 28 + 66 = 122 mm along y.
inline constexpr double kPalmHeight = 0.074;        // m
inline constexpr double kPalmLobeRadius = 0.028;    // m
inline constexpr double kPalmCentreRadius = 0.030;  // m, fills the triangle between the lobes
// Knuckle (rotating base, fixed for the thumb): 45 mm diameter, 30 mm tall above the palm.
inline constexpr double kKnuckleRadius = 0.0225;  // m
inline constexpr double kKnuckleHeight = 0.030;   // m
// Links: about 28 mm wide (along the joint axis) and 27-29 mm thick (along the closing
// direction); the distal link tapers to about 14 mm thick at the tip. The distal link is a
// full-thickness box up to kDistalTaperStart from its axis, then a 14 mm thick tip box.
inline constexpr double kLinkWidth = 0.028;           // m, along the joint axes
inline constexpr double kProximalThickness = 0.029;   // m
inline constexpr double kDistalThickness = 0.027;     // m
inline constexpr double kDistalTipThickness = 0.014;  // m
inline constexpr double kDistalTaperStart = 0.040;    // m from the distal axis

// ---- Friction [RWS material table; DESIGN] ----
inline constexpr double kFingertipFriction = 0.7;  // rubber-like fingertip on plastic
inline constexpr double kLinkFriction = 0.4;       // plastic on plastic

inline constexpr int kJointCount = 7;
inline constexpr int kFingerCount = 3;

// Joint indices (SDHLibrary axis numbering, DESIGN section 7).
enum Joint : int {
  kBaseRotation = 0,
  kFinger1Proximal = 1,
  kFinger1Distal = 2,
  kThumbProximal = 3,
  kThumbDistal = 4,
  kFinger3Proximal = 5,
  kFinger3Distal = 6,
};

}  // namespace sdh2

using JointVector = Eigen::Matrix<double, sdh2::kJointCount, 1>;  // rad, sdh2::Joint order

struct JointSpec {
  std::string name;
  double lower = 0;       // rad
  double upper = 0;       // rad
  double max_torque = 0;  // N m
  double max_speed = 0;   // rad/s
};

// One finger: number 1-3 (2 = thumb), its base on the palm and its joints.
struct FingerSpec {
  int number = 1;
  Eigen::Vector2d base_xy = Eigen::Vector2d::Zero();  // m, base axis in the hand frame
  // Yaw of the knuckle frame about hand z at base rotation 0: the knuckle frame's +x is the
  // finger's closing direction. Yaw = yaw_at_zero + rotation_sign * q[kBaseRotation].
  double yaw_at_zero = 0;    // rad
  double rotation_sign = 0;  // +1 finger 1, -1 finger 3, 0 thumb (no rotation joint)
  int proximal_joint = 1;    // index into JointVector
  int distal_joint = 2;      // index into JointVector
  int knuckle_link = 1;      // index into HandModel::links
  int proximal_link = 2;
  int distal_link = 3;
};

// A convex collision shape in a link frame. Box: half_extents along the shape axes.
// Capsule and cylinder: along the shape z axis, `radius`, and `half_height` is half the
// length of the cylindrical part (a capsule adds hemispheres of `radius` at both ends).
struct CollisionShape {
  enum class Kind { kBox, kCapsule, kCylinder };
  Kind kind = Kind::kBox;
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();  // m, kBox
  double radius = 0;                                       // m, kCapsule / kCylinder
  double half_height = 0;                                  // m, kCapsule / kCylinder
  Eigen::Isometry3d link_from_shape = Eigen::Isometry3d::Identity();
  double friction = sdh2::kLinkFriction;  // Coulomb coefficient against plastic
  bool fingertip = false;                 // the rubber-like pad at the finger's end

  double Volume() const;  // m^3
  bool operator==(const CollisionShape& o) const;
};
std::ostream& operator<<(std::ostream& os, const CollisionShape& s);
const char* ToString(CollisionShape::Kind k);

// A rigid link. Its frame sits on its joint axis; the joint rotates the link frame about
// `axis` (a unit vector in the link frame, which at angle 0 coincides with
// parent_from_link_at_zero's frame): parent_from_link(angle) = parent_from_link_at_zero *
// AngleAxis(angle, axis). Angle = joint_scale * q[joint]; joint = -1 for a link fixed to its
// parent.
struct LinkSpec {
  std::string name;
  int parent = -1;           // index into HandModel::links, -1 for the palm (the root)
  int joint = -1;            // index into JointVector, -1 = fixed to the parent
  double joint_scale = 1.0;  // coupling: the base rotation drives finger 3 with -1
  int finger = 0;            // 1-3, 0 for the palm
  Eigen::Isometry3d parent_from_link_at_zero = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double mass = 0;                                           // kg
  Eigen::Vector3d com_in_link = Eigen::Vector3d::Zero();     // m
  Eigen::Matrix3d inertia_at_com = Eigen::Matrix3d::Zero();  // kg m^2, link axes
  std::vector<CollisionShape> shapes;

  bool operator==(const LinkSpec& o) const;
};
std::ostream& operator<<(std::ostream& os, const LinkSpec& l);

// The read-only hand model. Links are ordered parents first: palm, then per finger 1, 2, 3
// its knuckle, proximal and distal link.
struct HandModel {
  std::vector<LinkSpec> links;
  std::array<JointSpec, sdh2::kJointCount> joints;
  std::array<FingerSpec, sdh2::kFingerCount> fingers;       // fingers[i] is finger number i + 1
  double proximal_axis_height = sdh2::kProximalAxisHeight;  // m
  double proximal_length = sdh2::kProximalLength;           // m
  double distal_length = sdh2::kDistalLength;               // m
  // m: the distal link's half thickness on its closing side at `pad_depth` from the tip,
  // i.e. how far the pad surface lies from the link axis where grasps touch.
  double pad_offset = sdh2::kDistalTipThickness / 2;

  double TotalMass() const;  // kg
  const FingerSpec& finger(int number) const { return fingers.at(number - 1); }
  // Clamps every joint into its limits.
  JointVector Clamp(const JointVector& q) const;
  bool WithinLimits(const JointVector& q, double tolerance = 1e-9) const;
};

// The SDH-2 with the numbers above.
HandModel MakeSdh2();

}  // namespace ecvgrasp
