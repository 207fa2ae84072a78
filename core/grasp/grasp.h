// SPDX-License-Identifier: MIT
// Grasps: the six Elementary Grasping Actions (DESIGN section 6) turned into hand poses.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "core/edges/contours.h"
#include "core/grasp/grasp_file.h"
#include "core/hand/sdh2.h"
#include "core/texture/ids.h"

namespace ecvgrasp {

// Names used verbatim in outputs.
enum class EgaType { kE2Ega1, kE2Ega2, kE2Ega3, kS2Ega1, kS3Ega1, kS2Ega3 };
inline constexpr int kEgaTypeCount = 6;
const char* ToString(EgaType t);  // "e2EGA1", ...
std::optional<EgaType> EgaTypeFromString(const std::string& s);
int FingerCount(EgaType t);  // 3 for s3EGA1, else 2
inline constexpr EgaType kAllEgaTypes[kEgaTypeCount] = {EgaType::kE2Ega1, EgaType::kE2Ega2,
                                                        EgaType::kE2Ega3, EgaType::kS2Ega1,
                                                        EgaType::kS3Ega1, EgaType::kS2Ega3};

struct GraspContact {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   // m, the grasp set's frame
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // unit, the direction the finger pushes
  // The contact region: the stretch of boundary along unit `region_axis`, +-region_half_length
  // (m) about the point; zero for edge grasps, whose contacts are the contour centres.
  Eigen::Vector3d region_axis = Eigen::Vector3d::Zero();
  double region_half_length = 0;
  int finger = 0;  // 1-3 (2 = thumb), or 13 for fingers 1 and 3 together (two-finger mode)

  bool operator==(const GraspContact& o) const;
};

// The features a grasp came from (ids index the hierarchy's lists; empty/invalid if none).
struct GraspSource {
  std::vector<ContourId>
      contours;           // edge grasps: the pair's contours (pinches: the one edge first)
  int contour_pair = -1;  // index into contour_pairs
  SurfaceId surface;      // surface grasps
  std::vector<SurflingId> surflings;  // boundary surflings, one per contact
  bool operator==(const GraspSource& o) const;
};

// Visual quality measures for ranking (DESIGN section 6); every grasp has all of them.
struct GraspQuality {
  double feature_size = 0;       // m: mean contour length (edges), sqrt of surface area (surfaces)
  double confidence = 0;         // [0, 1]: mean confidence of the source features
  double span = 0;               // m: largest distance between two contacts
  double centroid_distance = 0;  // m: contacts' centre to the supporting surface's centroid
                                 // (edges: to the midpoint of the contour pair)
  double normal_agreement = 0;   // [0, 1]: pairs (-n_a . n_b + 1) / 2; triplets 1 - |sum n| / 3;
                                 // pinches 1 (their contacts oppose by construction)
  bool operator==(const GraspQuality& o) const;
};

struct Grasp {
  int id = 0;
  EgaType type = EgaType::kS2Ega1;
  int fingers = 2;
  std::vector<GraspContact> contacts;
  Eigen::Vector3d approach = Eigen::Vector3d::UnitZ();  // unit, hand +z in the set's frame
  // The hand at its pre-grasp pose, in the grasp set's frame ("world" or "camera").
  Eigen::Isometry3d frame_from_hand = Eigen::Isometry3d::Identity();
  JointVector preshape = JointVector::Zero();   // rad, opened beyond the contacts
  JointVector contact_q = JointVector::Zero();  // rad, fingertips at the contacts
  bool reachable = true;  // false: kept, shown and counted, but the hand cannot reach it
  GraspSource source;
  GraspQuality quality;

  bool operator==(const Grasp& o) const;
};
std::ostream& operator<<(std::ostream& os, const Grasp& g);

// Why a generated grasp was not kept.
enum class DiscardReason {
  kVisualCollision,  // the pre-grasp hand contains, or reaches behind, visual features
  kTableCollision,   // the pre-grasp hand reaches below the table plane
};
const char* ToString(DiscardReason r);  // "collision_visual", "collision_table"

// Per type: how many candidates each step saw and removed. Keys are stable (outputs, tests).
struct EgaCounts {
  long candidates = 0;        // feature combinations considered
  long table = 0;             // skipped: they rest only on table features
  long span = 0;              // rejected: too far apart (or too close) for the hand
  long friction = 0;          // rejected: normals not opposing within pi +- beta
  long region = 0;            // rejected: contact regions do not overlap (pairs)
  long spanning = 0;          // rejected: normals do not positively span the plane (triplets)
  long cones = 0;             // rejected: friction cones without a common point (triplets)
  long generated = 0;         // turned into hand poses
  long unreachable = 0;       // generated, kept, marked unreachable
  long collision_visual = 0;  // generated, discarded
  long collision_table = 0;   // generated, discarded
  long kept = 0;              // in the grasp list (reachable or not)
  bool operator==(const EgaCounts& o) const;
};

struct GraspSet {
  std::string frame = "camera";                            // "camera" (left camera) or "world"
  std::vector<Grasp> grasps;                               // kept: ids 0, 1, ... in list order
  std::vector<std::pair<Grasp, DiscardReason>> discarded;  // for display and counting
  std::map<EgaType, EgaCounts> counts;                     // every type present
  // Why a whole family produced nothing, e.g. "no contour pairs", "no surfaces".
  std::vector<std::string> notes;
  // The same, counted: edge EGAs skipped because the hierarchy has no contour pairs, surface
  // EGAs skipped because it has no surfaces (each 0 or 1 per scene; the report adds them up).
  long skipped_no_contour_pairs = 0;
  long skipped_no_surfaces = 0;
};

// Re-expresses every grasp (contacts, approach, hand pose) in the world frame.
void TransformToWorld(GraspSet& set, const Eigen::Isometry3d& world_from_cam);

// The kept grasps as grasps.json records: quality holds the measures above and `reachable`,
// source the feature ids and which finger touches each contact ("contact_fingers", 13 for
// fingers 1 and 3 together).
GraspFile ToGraspFile(const GraspSet& set);

}  // namespace ecvgrasp
