// SPDX-License-Identifier: MIT
#include "core/texture/texture_branch.h"

#include <type_traits>
#include <utility>

#include "core/common/timer.h"
#include "core/io/json_file.h"

namespace ecvgrasp {

namespace {

// Float vectors (colours) at their shortest decimal form (JsonFloat), doubles as they are.
template <class Vec>
nlohmann::json Arr(const Vec& v) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i) {
    if constexpr (std::is_same_v<typename Vec::Scalar, float>) {
      a.push_back(JsonFloat(v(i)));
    } else {
      a.push_back(v(i));
    }
  }
  return a;
}

template <class Ids>
nlohmann::json IdList(const Ids& ids) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& id : ids) a.push_back(id.value);
  return a;
}

}  // namespace

TextureDisparity ComputeTextureDisparity(const StereoFrame& frame,
                                         const TextureBranchOptions& options) {
  options.Check();
  TextureDisparity d;
  std::vector<std::pair<std::string, double>> ms;
  StageTimer timer(ms);
  d.disparity_range = DisparityRangeFor(frame.rig, options.disparity);
  d.disparity = ComputeDisparity(frame.left, frame.right, frame.rig, options.disparity);
  timer.Done("disparity");
  d.texlets = ExtractTexlets(frame.left, d.disparity, frame.rig, options.texlets);
  timer.Done("texlets");
  d.ms = ms[0].second;
  d.texlets_ms = ms[1].second;
  return d;
}

TextureBranchResult RunTextureBranch(const StereoFrame& frame, const TextureBranchOptions& options,
                                     const EdgeFeatures& edges, TextureDisparity* disparity) {
  options.Check();
  TextureBranchResult r;
  TextureDisparity own;
  if (disparity == nullptr) {
    own = ComputeTextureDisparity(frame, options);
    disparity = &own;
  }
  r.disparity_range = disparity->disparity_range;
  r.disparity = std::move(disparity->disparity);
  r.timings_ms.emplace_back("disparity", disparity->ms);
  r.timings_ms.emplace_back("texlets", disparity->texlets_ms);
  StageTimer timer(r.timings_ms);
  r.grid = HexGrid::For(frame.left.cols, frame.left.rows, options.texlets);
  r.texlets = std::move(disparity->texlets);
  if (edges.contours && edges.segments) {
    r.seams =
        FindSeams(*edges.contours, *edges.segments, r.texlets, r.grid, frame.rig, options.seams);
    r.cut_links = CutLinksAcrossSeams(r.seams, r.texlets);
  }
  timer.Done("seams");
  r.surflings = BuildSurflings(r.texlets, r.grid, frame.rig, options.surflings);
  timer.Done("surflings");
  r.surfaces = BuildSurfaces(r.texlets, r.surflings, r.grid, frame.rig, options.surfaces);
  timer.Done("surfaces");
  r.table = FindTablePlane(r.texlets, frame.rig, options.table);
  FlagOnTable(r.table, options.table, r.texlets, r.surflings, r.surfaces);
  timer.Done("table");
  if (options.links.record) {
    r.links = RecordLinkDecisions(r.texlets, r.surflings, r.grid, frame.rig, options.texlets,
                                  options.surflings, options.surfaces);
    timer.Done("link records");
  }
  return r;
}

nlohmann::json TextureHierarchyToJson(const TextureBranchResult& r) {
  nlohmann::json texlets = nlohmann::json::array();
  for (const Texlet& t : r.texlets) {
    texlets.push_back({{"id", t.id.value},
                       {"grid", {t.grid_row, t.grid_col}},
                       {"pixel", Arr(t.pixel)},
                       {"colour", Arr(t.colour)},
                       {"disparity", t.disparity},
                       {"valid_fraction", t.valid_fraction},
                       {"position", Arr(t.position)},
                       {"normal", Arr(t.normal)},
                       {"confidence", t.confidence},
                       {"neighbours", IdList(t.neighbours)},
                       {"surfling", t.surfling.value},
                       {"on_table", t.on_table}});
  }
  nlohmann::json seams = nlohmann::json::array();
  for (const Seam& s : r.seams) {
    seams.push_back({{"contour", s.contour.value},
                     {"a", Arr(s.a)},
                     {"b", Arr(s.b)},
                     {"step", s.step},
                     {"side_delta_e", s.side_delta_e},
                     {"side_texlets", {s.side_texlets[0], s.side_texlets[1]}}});
  }
  nlohmann::json surflings = nlohmann::json::array();
  for (const Surfling& s : r.surflings) {
    nlohmann::json j = {{"id", s.id.value},
                        {"texlets", IdList(s.texlets)},
                        {"pool", s.pool},
                        {"centre", Arr(s.centre)},
                        {"normal", Arr(s.normal)},
                        {"major_axis", Arr(s.major_axis)},
                        {"length", s.length},
                        {"width", s.width},
                        {"colour", Arr(s.colour)},
                        {"confidence", s.confidence},
                        {"surface", s.surface.value},
                        {"boundary", s.boundary},
                        {"corner", s.corner},
                        {"on_table", s.on_table}};
    if (s.boundary) {
      j["boundary_direction"] = Arr(s.boundary_direction);
      j["boundary_point"] = Arr(s.boundary_point);
    }
    surflings.push_back(std::move(j));
  }
  nlohmann::json surfaces = nlohmann::json::array();
  for (const Surface& f : r.surfaces) {
    nlohmann::json boundary = nlohmann::json::array();
    for (SurflingId b : f.boundary_surflings) {
      const Surfling& s = r.surflings[b.value];
      boundary.push_back({{"surfling", b.value},
                          {"direction", Arr(s.boundary_direction)},
                          {"point", Arr(s.boundary_point)},
                          {"corner", s.corner}});
    }
    surfaces.push_back({{"id", f.id.value},
                        {"surflings", IdList(f.surflings)},
                        {"boundary", std::move(boundary)},
                        {"texlet_count", f.texlet_count},
                        {"centroid", Arr(f.centroid)},
                        {"normal", Arr(f.normal)},
                        {"plane_rms", f.plane_rms},
                        {"on_table", f.on_table},
                        {"is_table", f.is_table}});
  }
  nlohmann::json table = {{"found", r.table.found()},
                          {"source", ToString(r.table.source)},
                          {"plane", Arr(r.table.plane_in_cam)},
                          {"inliers", r.table.inliers}};
  return {{"texlets", std::move(texlets)},
          {"seams", std::move(seams)},
          {"surflings", std::move(surflings)},
          {"surfaces", std::move(surfaces)},
          {"table", std::move(table)}};
}

}  // namespace ecvgrasp
