// SPDX-License-Identifier: MIT
#include "render/osmesa/grasp_drawing.h"

#include <fmt/format.h>

#include <cmath>

#include "core/common/units.h"
#include "core/geometry/pose.h"
#include "render/osmesa/hand_drawing.h"
#include "render/overlay/grasp_layers.h"

namespace ecvgrasp {

Rgba EgaRgba(EgaType type, float alpha) {
  const cv::Scalar c = EgaColour(type);
  return RgbaFromBgr(c[0], c[1], c[2], alpha);
}

void AddGrasp(DrawList& draw, const Grasp& grasp, const HandModel& model, double mu, HandPose hand,
              double size) {
  const Rgba colour = EgaRgba(grasp.type);
  for (const GraspContact& c : grasp.contacts) {
    AddContact(draw, c.point, c.normal, mu, colour, size);
    if (c.region_half_length > 0) {
      draw.AddLine(c.point - c.region_half_length * c.region_axis,
                   c.point + c.region_half_length * c.region_axis, colour, 2);
    }
  }
  if (hand == HandPose::kNone) return;
  const JointVector& q = hand == HandPose::kContact ? grasp.contact_q : grasp.preshape;
  // Unreachable grasps get a reddish hand: the page marks them too.
  const Rgba hand_colour =
      grasp.reachable ? Rgba(0.55f, 0.57f, 0.62f, 1.0f) : Rgba(0.7f, 0.35f, 0.35f, 1.0f);
  AddHand(draw, model, grasp.frame_from_hand, q, hand_colour);
}

Layer3D GraspsLayer3D(const GraspSet& set, const HandModel& model, double mu) {
  Layer3D layer;
  layer.id = "3d-grasps";
  layer.title = "Grasps (contacts)";
  layer.branch = "grasps (3D)";
  layer.caption =
      "Every kept grasp's contacts in the colour of its EGA type: a ball at the contact and an "
      "arrow along the direction the finger pushes. Select a grasp in the table for its hand, "
      "friction cones and trial.";
  long contacts = 0;
  for (const Grasp& g : set.grasps) {
    const Rgba colour = EgaRgba(g.type);
    for (const GraspContact& c : g.contacts) {
      layer.draw.AddSphere(c.point, 0.003, colour, 6, 10);
      layer.draw.AddArrow(c.point - 0.02 * c.normal, c.point, colour, 2, 0.3);
      ++contacts;
    }
    ExportNode node;
    node.name = fmt::format("grasp {} ({})", g.id, ToString(g.type));
    AddGrasp(node.draw, g, model, mu, HandPose::kPreshape);
    layer.export_parts.push_back(std::move(node));
  }
  layer.counts = {{"grasps", static_cast<long>(set.grasps.size())}, {"contacts", contacts}};
  return layer;
}

Layer3D GraspHandsLayer3D(const GraspSet& set, const HandModel& model, double mu) {
  Layer3D layer;
  layer.id = "3d-grasp-hands";
  layer.title = "Grasps (a hand per type)";
  layer.branch = "grasps (3D)";
  layer.caption =
      "For each EGA type its first reachable grasp: the SDH-2 at the pre-grasp pose (opened "
      "beyond the contacts), the contacts with push directions and friction cones in the type's "
      "colour.";
  long hands = 0;
  for (EgaType type : kAllEgaTypes) {
    const Grasp* pick = nullptr;
    for (const Grasp& g : set.grasps) {
      if (g.type != type) continue;
      if (!pick || (!pick->reachable && g.reachable)) pick = &g;
      if (pick->reachable) break;
    }
    if (!pick) continue;
    AddGrasp(layer.draw, *pick, model, mu, HandPose::kPreshape);
    ++hands;
  }
  layer.counts = {{"hands", hands}};
  return layer;
}

InspectionView GraspView(const Grasp& grasp, const Eigen::Vector3d& up,
                         const Eigen::Vector3d& eye_hint, int width, int height,
                         double elevation_deg, double distance) {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const GraspContact& c : grasp.contacts) centre += c.point;
  if (!grasp.contacts.empty()) centre /= static_cast<double>(grasp.contacts.size());
  // The direction the view must be across: between the first two contacts, or for a single
  // push direction (three fingers: the thumb's), that direction.
  Eigen::Vector3d across = Eigen::Vector3d::UnitX();
  if (grasp.contacts.size() >= 2) {
    across = grasp.contacts[1].point - grasp.contacts[0].point;
  } else if (grasp.contacts.size() == 1) {
    across = grasp.contacts[0].normal;
  }
  if (grasp.contacts.size() >= 3) across = grasp.contacts[1].normal;  // finger 2 is the thumb
  across -= across.dot(up) * up;
  if (across.norm() < 1e-9) across = up.unitOrthogonal();
  across.normalize();
  Eigen::Vector3d side = up.cross(across);
  Eigen::Vector3d hint = eye_hint - centre;
  hint -= hint.dot(up) * up;
  if (side.dot(hint) < 0) side = -side;
  const double e = elevation_deg * kDegToRad;
  const Eigen::Vector3d eye = centre + distance * (std::cos(e) * side + std::sin(e) * up);
  InspectionView view;
  view.id = fmt::format("grasp-{}", grasp.id);
  view.title = fmt::format("grasp {} from the side", grasp.id);
  view.camera.width = width;
  view.camera.height = height;
  // 50 degrees across the width.
  view.camera.fx = view.camera.fy = 0.5 * width / std::tan(25.0 * kDegToRad);
  view.camera.cx = 0.5 * width - 0.5;
  view.camera.cy = 0.5 * height - 0.5;
  // Aim a little above the contacts: the hand sits above them.
  view.world_from_cam = LookAt(eye, centre + 0.03 * up, up);
  return view;
}

}  // namespace ecvgrasp
