// SPDX-License-Identifier: MIT
// The grasps: the six EGAs of both branches' hierarchy with SDH-2 hand poses (core/grasp),
// in the world frame when the calibration knows world_from_cam, else the left camera's.
#include <fmt/format.h>

#include <cmath>

#include "app/stages/stages.h"
#include "core/common/timer.h"
#include "render/osmesa/grasp_drawing.h"
#include "render/overlay/grasp_layers.h"

namespace ecvgrasp {
namespace {

std::string Mm(double m) { return fmt::format("{:.1f}", m * 1000); }

std::string Sources(const Grasp& g) {
  std::string s;
  if (!g.source.contours.empty()) {
    s = "contours";
    for (ContourId c : g.source.contours) s += fmt::format(" {}", c.value);
  }
  if (g.source.surface.valid()) {
    s = fmt::format("surface {}, surflings", g.source.surface.value);
    for (SurflingId f : g.source.surflings) s += fmt::format(" {}", f.value);
  }
  return s;
}

std::string Fingers(const Grasp& g) {
  std::string s;
  for (const GraspContact& c : g.contacts) {
    s += (s.empty() ? "" : " ") + (c.finger == 13 ? std::string("1+3") : std::to_string(c.finger));
  }
  return s;
}

ReportTable TypeTable(const GraspSet& set) {
  ReportTable t;
  t.id = "grasp-counts";
  t.title = "Grasps per type";
  t.caption =
      "Candidates per type and what removed them, in the order the constraints are tested "
      "(table features, span, friction, region overlap, positive spanning, friction-cone "
      "intersection); generated grasps then lose those whose pre-grasp hand collides with the "
      "visual representation or the table. Unreachable grasps are kept and marked.";
  for (const std::string& note : set.notes) t.caption += " " + note + ".";
  t.columns = {"type",
               "fingers",
               "candidates",
               "table",
               "span",
               "friction",
               "region",
               "spanning",
               "cones",
               "generated",
               "unreachable",
               "collision (visual)",
               "collision (table)",
               "kept"};
  t.numeric.assign(t.columns.size(), true);
  t.numeric[0] = false;
  for (EgaType type : kAllEgaTypes) {
    const EgaCounts& c = set.counts.at(type);
    t.rows.push_back({ToString(type), std::to_string(FingerCount(type)),
                      std::to_string(c.candidates), std::to_string(c.table), std::to_string(c.span),
                      std::to_string(c.friction), std::to_string(c.region),
                      std::to_string(c.spanning), std::to_string(c.cones),
                      std::to_string(c.generated), std::to_string(c.unreachable),
                      std::to_string(c.collision_visual), std::to_string(c.collision_table),
                      std::to_string(c.kept)});
    t.row_swatches.push_back(EgaColourHex(type));
  }
  return t;
}

ReportTable GraspTable(const GraspSet& set) {
  ReportTable t;
  t.id = "grasp-list";
  t.title = "Grasps";
  t.caption = fmt::format(
      "Every kept grasp ({} frame; grasps.json holds the hand poses and pre-shapes). Quality: "
      "span and feature size in mm, confidence of the source features, distance of the "
      "contacts' centre from the supporting surface's centroid (mm), normal agreement in [0, 1].",
      set.frame);
  t.columns = {"id",           "type",       "fingers",       "reachable",        "span (mm)",
               "feature (mm)", "confidence", "centroid (mm)", "normal agreement", "source"};
  t.numeric = {true, false, false, false, true, true, true, true, true, false};
  t.filter_columns = {1, 3};  // type, reachable
  for (const Grasp& g : set.grasps) {
    t.row_keys.push_back(fmt::format("grasp-{}", g.id));
    t.rows.push_back({std::to_string(g.id), ToString(g.type), Fingers(g),
                      g.reachable ? "yes" : "unreachable", Mm(g.quality.span),
                      Mm(g.quality.feature_size), fmt::format("{:.2f}", g.quality.confidence),
                      Mm(g.quality.centroid_distance),
                      fmt::format("{:.2f}", g.quality.normal_agreement), Sources(g)});
    t.row_swatches.push_back(EgaColourHex(g.type));
  }
  return t;
}

double Round(double x) { return std::round(x * 100) / 100; }

// The page's 2D drawing of a selected grasp: per grasp key, its contacts projected into the left
// image (u, v: px, pixel centres at integers, as core/geometry's PinholeCamera) and the image
// point 2 cm along each push direction (nu, nv); contacts behind the camera are left out.
nlohmann::json GraspContactsData(const StereoFrame& frame, const GraspSet& set) {
  const StereoRig& rig = frame.rig;
  // The grasp set's frame is the views' world frame (the camera's when the rig has no pose).
  const Eigen::Isometry3d cam_from_set = ViewWorldFromCam(rig).inverse();
  nlohmann::json grasps = nlohmann::json::object();
  for (const Grasp& g : set.grasps) {
    nlohmann::json contacts = nlohmann::json::array();
    for (const GraspContact& c : g.contacts) {
      const Eigen::Vector3d p = cam_from_set * c.point;
      const Eigen::Vector3d q = cam_from_set * (c.point + 0.02 * c.normal);
      if (p.z() <= 1e-6 || q.z() <= 1e-6) continue;
      const Eigen::Vector2d uv = rig.camera.Project(p), nuv = rig.camera.Project(q);
      contacts.push_back(
          {{"finger", c.finger == 13 ? std::string("1+3") : std::to_string(c.finger)},
           {"u", Round(uv.x())},
           {"v", Round(uv.y())},
           {"nu", Round(nuv.x())},
           {"nv", Round(nuv.y())}});
    }
    grasps[fmt::format("grasp-{}", g.id)] = {{"id", g.id},
                                             {"type", ToString(g.type)},
                                             {"colour", EgaColourHex(g.type)},
                                             {"reachable", g.reachable},
                                             {"contacts", contacts}};
  }
  return {{"width", rig.camera.width}, {"height", rig.camera.height}, {"grasps", grasps}};
}

}  // namespace

PipelineStage GraspStage() {
  PipelineStage s;
  s.name = "grasps";
  s.run = [](const PipelineOptions& options, PipelineState& state,
             std::vector<std::pair<std::string, double>>& timings_ms) {
    StageTimer timer(timings_ms);
    GraspInput in;
    if (state.edges) {
      in.segments = &state.edges->segments;
      in.contours = &state.edges->contours;
      in.contour_pairs = &state.edges->contour_pairs;
    }
    if (state.texture) {
      in.texlets = &state.texture->texlets;
      in.surflings = &state.texture->surflings;
      in.surfaces = &state.texture->surfaces;
      in.table = &state.texture->table;
    }
    static const HandModel hand = MakeSdh2();
    GraspSet set = GenerateGrasps(in, hand, options.grasps);
    if (state.frame.rig.world_from_cam) TransformToWorld(set, *state.frame.rig.world_from_cam);
    state.grasps = std::move(set);
    timer.Done("generation");
  };
  s.files = [](const PipelineState& state) {
    return std::vector<std::pair<std::string, nlohmann::json>>{
        {"grasps.json", GraspFileToJson(ToGraspFile(*state.grasps))}};
  };
  s.layers = [](const PipelineState& state) { return DrawGraspLayers(state.frame, *state.grasps); };
  s.page_data = [](const PipelineState& state) {
    return std::vector<std::pair<std::string, nlohmann::json>>{
        {"grasp_contacts", GraspContactsData(state.frame, *state.grasps)}};
  };
  s.layers_3d = [](const PipelineOptions& options, const PipelineState& state) {
    static const HandModel hand = MakeSdh2();
    const double mu = options.grasps.mu;
    return std::vector<Layer3D>{GraspsLayer3D(*state.grasps, hand, mu),
                                GraspHandsLayer3D(*state.grasps, hand, mu)};
  };
  s.pictures_3d = [](const PipelineOptions& options, const PipelineState& state) {
    // Each kept grasp from the side: the hand at its pre-grasp pose over the scene's true
    // geometry (none for a real pair), contacts and friction cones.
    static const HandModel hand = MakeSdh2();
    auto backdrop = std::make_shared<DrawList>();
    if (state.scene) AddSceneGeometry(*state.scene, *backdrop);
    const StereoRig& rig = state.frame.rig;
    const int width = options.views.picture_width;
    const int height = std::max(16, width * 3 / 4);
    std::vector<RowPictures3D> out;
    for (const Grasp& g : state.grasps->grasps) {
      RowPictures3D p;
      p.key = fmt::format("grasp-{}", g.id);
      p.id = fmt::format("grasp-{}-side", g.id);
      p.title = fmt::format("Grasp {} ({}) from the side", g.id, ToString(g.type));
      p.caption = fmt::format(
          "The SDH-2 at the pre-grasp pose{}, contacts with push directions and friction cones "
          "(mu {:.2f}).",
          g.reachable ? "" : " (unreachable: red)", options.grasps.mu);
      p.view = GraspView(g, ViewUp(rig), ViewWorldFromCam(rig).translation(), width, height);
      const double mu = options.grasps.mu;
      p.frame = [backdrop, g, mu](int) {
        DrawList d = *backdrop;
        AddGrasp(d, g, hand, mu, HandPose::kPreshape);
        return d;
      };
      out.push_back(std::move(p));
    }
    return out;
  };
  s.tables = [](const PipelineState& state) {
    return std::vector<ReportTable>{TypeTable(*state.grasps), GraspTable(*state.grasps)};
  };
  s.counts = [](const PipelineState& state) {
    const GraspSet& g = *state.grasps;
    std::vector<StageCount> c;
    long discarded_visual = 0, discarded_table = 0, unreachable = 0;
    for (EgaType t : kAllEgaTypes) {
      const EgaCounts& n = g.counts.at(t);
      c.push_back({fmt::format("{} grasps kept", ToString(t)), n.kept});
      discarded_visual += n.collision_visual;
      discarded_table += n.collision_table;
      unreachable += n.unreachable;
    }
    c.push_back({"grasps kept", static_cast<long>(g.grasps.size()), "grasps"});
    c.push_back({"grasps unreachable (kept, marked)", unreachable});
    c.push_back({"grasps discarded: collision with the visual representation", discarded_visual});
    c.push_back({"grasps discarded: collision with the table", discarded_table});
    c.push_back({"edge grasps skipped: no contour pairs", g.skipped_no_contour_pairs});
    c.push_back({"surface grasps skipped: no surfaces", g.skipped_no_surfaces});
    return c;
  };
  return s;
}

}  // namespace ecvgrasp
