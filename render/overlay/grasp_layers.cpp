// SPDX-License-Identifier: MIT
#include "render/overlay/grasp_layers.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "render/overlay/draw_util.h"

namespace ecvgrasp {
namespace {

constexpr int kShift = 4;
constexpr double kOne = 1 << kShift;

cv::Point Fixed(const Eigen::Vector2d& p) {
  return cv::Point(static_cast<int>(std::lround(p.x() * kOne)),
                   static_cast<int>(std::lround(p.y() * kOne)));
}

struct Projector {
  const StereoRig& rig;
  Eigen::Isometry3d cam_from_set = Eigen::Isometry3d::Identity();
  bool operator()(const Eigen::Vector3d& p_in_set, Eigen::Vector2d& px) const {
    const Eigen::Vector3d p = cam_from_set * p_in_set;
    if (!(p.z() > 1e-6)) return false;
    px = rig.camera.Project(p);
    return px.allFinite() && std::abs(px.x()) < 1e5 && std::abs(px.y()) < 1e5;
  }
};

Projector MakeProjector(const StereoFrame& frame, const GraspSet& set) {
  Projector p{frame.rig};
  if (set.frame == "world" && frame.rig.world_from_cam) {
    p.cam_from_set = frame.rig.world_from_cam->inverse();
  }
  return p;
}

void Line(cv::Mat& img, const Eigen::Vector2d& a, const Eigen::Vector2d& b, const cv::Scalar& c,
          int thickness) {
  cv::line(img, Fixed(a), Fixed(b), c, thickness, cv::LINE_AA, kShift);
}

void Arrow(cv::Mat& img, const Eigen::Vector2d& a, const Eigen::Vector2d& b, const cv::Scalar& c,
           int thickness) {
  cv::arrowedLine(img, Fixed(a), Fixed(b), c, thickness, cv::LINE_AA, kShift, 0.25);
}

// One grasp: the approach as a thin arrow from 4 cm before the contacts' centre to it, every
// contact a disc with its normal as a 2 cm arrow and, for surface grasps, its region as a bar.
void DrawGrasp(cv::Mat& img, const Projector& project, const Grasp& g, const cv::Scalar& colour,
               bool filled, int t) {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const GraspContact& c : g.contacts) centre += c.point;
  centre /= std::max<size_t>(1, g.contacts.size());
  Eigen::Vector2d a, b;
  if (project(centre - 0.04 * g.approach, a) && project(centre, b)) {
    Arrow(img, a, b, colour, std::max(1, t - 1));
  }
  for (const GraspContact& c : g.contacts) {
    Eigen::Vector2d p, q;
    if (!project(c.point, p)) continue;
    if (project(c.point + 0.02 * c.normal, q)) Arrow(img, p, q, colour, t);
    if (c.region_half_length > 0 && !c.region_axis.isZero()) {
      Eigen::Vector2d r0, r1;
      if (project(c.point - c.region_half_length * c.region_axis, r0) &&
          project(c.point + c.region_half_length * c.region_axis, r1)) {
        Line(img, r0, r1, colour, t);
      }
    }
    cv::circle(img, Fixed(p), static_cast<int>(3.5 * t * kOne), colour, filled ? cv::FILLED : t,
               cv::LINE_AA, kShift);
  }
}

}  // namespace

cv::Scalar EgaColour(EgaType t) {
  switch (t) {  // BGR
    case EgaType::kE2Ega1:
      return {60, 76, 231};  // red
    case EgaType::kE2Ega2:
      return {34, 126, 230};  // orange
    case EgaType::kE2Ega3:
      return {15, 196, 241};  // yellow
    case EgaType::kS2Ega1:
      return {113, 204, 46};  // green
    case EgaType::kS3Ega1:
      return {219, 152, 52};  // blue
    case EgaType::kS2Ega3:
      return {182, 89, 155};  // purple
  }
  return {255, 255, 255};
}

std::string EgaColourHex(EgaType t) {
  const cv::Scalar c = EgaColour(t);
  return fmt::format("#{:02x}{:02x}{:02x}", static_cast<int>(c[2]), static_cast<int>(c[1]),
                     static_cast<int>(c[0]));
}

std::vector<ReportLayer> DrawGraspLayers(const StereoFrame& frame, const GraspSet& set) {
  const Projector project = MakeProjector(frame, set);
  const int t = std::max(1, frame.left.cols / 640);
  ReportLayer kept;
  kept.id = "grasps";
  kept.title = "Grasps";
  kept.branch = "grasps";
  kept.caption =
      "Kept grasps: contacts (discs) with their normals (arrows) and regions (bars), the "
      "approach as a thin arrow onto the contacts' centre; colour by type: e2EGA1 red, e2EGA2 "
      "orange, e2EGA3 yellow, s2EGA1 green, s3EGA1 blue, s2EGA3 purple; hollow discs: "
      "unreachable.";
  kept.image = DimmedBackground(frame.left);
  long unreachable = 0;
  for (const Grasp& g : set.grasps) {
    DrawGrasp(kept.image, project, g, EgaColour(g.type), g.reachable, t);
    unreachable += g.reachable ? 0 : 1;
  }
  kept.counts = {{"grasps", static_cast<long>(set.grasps.size())}, {"unreachable", unreachable}};
  for (EgaType type : kAllEgaTypes) {
    const auto it = set.counts.find(type);
    kept.counts.push_back({ToString(type), it == set.counts.end() ? 0 : it->second.kept});
  }

  ReportLayer discarded;
  discarded.id = "grasps_discarded";
  discarded.title = "Discarded grasps";
  discarded.branch = "grasps";
  discarded.caption =
      "Grasps whose pre-grasp hand collides with the visual representation (magenta) or reaches "
      "below the table plane (cyan), drawn like the kept ones.";
  discarded.image = DimmedBackground(frame.left);
  long visual = 0, table = 0;
  for (const auto& [g, reason] : set.discarded) {
    const bool is_table = reason == DiscardReason::kTableCollision;
    DrawGrasp(discarded.image, project, g,
              is_table ? cv::Scalar(230, 210, 40) : cv::Scalar(200, 60, 220), true, t);
    (is_table ? table : visual) += 1;
  }
  discarded.counts = {
      {"discarded", visual + table}, {"collision_visual", visual}, {"collision_table", table}};
  return {kept, discarded};
}

}  // namespace ecvgrasp
