// SPDX-License-Identifier: MIT
#include "core/edges/edge_branch.h"

#include <fmt/format.h>

#include <cmath>
#include <exception>
#include <iterator>
#include <thread>

#include "core/common/errors.h"
#include "core/common/timer.h"
#include "core/common/units.h"
#include "core/edges/contour_bridges.h"
#include "core/io/json_file.h"

namespace ecvgrasp {
namespace {

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json Vec(const Eigen::Vector3f& v) {
  return {JsonFloat(v.x()), JsonFloat(v.y()), JsonFloat(v.z())};
}

// The columns of one 2D primitive's row in primitives2d (tens of thousands per pair, so rows
// of numbers rather than objects), every number at single precision.
constexpr const char* kPrimitiveColumns[] = {
    "u",          "v",        "orientation", "phase",   "amplitude", "coherence",
    "confidence", "length",   "kind",        "left_r",  "left_g",    "left_b",
    "middle_r",   "middle_g", "middle_b",    "right_r", "right_g",   "right_b"};

nlohmann::json PrimitiveRows(const std::vector<EdgePrimitive2D>& primitives) {
  nlohmann::json rows = nlohmann::json::array();
  rows.get_ref<nlohmann::json::array_t&>().reserve(primitives.size());
  auto f = [](double v) { return JsonFloat(static_cast<float>(v)); };
  for (const EdgePrimitive2D& p : primitives) {
    nlohmann::json row = nlohmann::json::array();
    auto& r = row.get_ref<nlohmann::json::array_t&>();
    r.reserve(std::size(kPrimitiveColumns));
    for (double v : {p.position.x(), p.position.y(), p.orientation, p.phase, p.amplitude,
                     p.coherence, p.confidence, p.length}) {
      r.emplace_back(f(v));
    }
    r.emplace_back(static_cast<int>(p.kind));
    for (const Eigen::Vector3f* c : {&p.colour_left, &p.colour_middle, &p.colour_right}) {
      for (int i = 0; i < 3; ++i) r.emplace_back(JsonFloat((*c)(i)));
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace

EdgeBranchResult RunEdgeBranch(const StereoFrame& frame, const EdgeBranchOptions& options) {
  options.Check();
  if (frame.left.empty()) throw InputError("--left", "", "empty image");
  if (frame.right.empty()) throw InputError("--right", "", "empty image");
  if (frame.left.size() != frame.right.size()) {
    throw InputError(
        "--right", "",
        fmt::format("image size {}x{} differs from the left image's {}x{}", frame.right.cols,
                    frame.right.rows, frame.left.cols, frame.left.rows));
  }
  if (frame.left.cols != frame.rig.camera.width || frame.left.rows != frame.rig.camera.height) {
    throw InputError(
        "--left", "",
        fmt::format("image size {}x{} differs from the calibration's {}x{}", frame.left.cols,
                    frame.left.rows, frame.rig.camera.width, frame.rig.camera.height));
  }
  EdgeBranchResult r;
  StageTimer timer(r.timings_ms);
  // The two images are independent: the right one on a second thread.
  std::exception_ptr right_error;
  std::thread right_thread([&] {
    try {
      r.right = ExtractPrimitives(frame.right, options.primitives);
    } catch (...) {
      right_error = std::current_exception();
    }
  });
  try {
    r.left = ExtractPrimitives(frame.left, options.primitives);
  } catch (...) {
    right_thread.join();
    throw;
  }
  right_thread.join();
  if (right_error) std::rethrow_exception(right_error);
  timer.Done("primitives");
  r.segments = MatchPrimitives(r.left, r.right, frame.rig, options.matching);
  timer.Done("matching");
  {
    const double offset =
        std::max(1.0, options.primitives.colour_offset * options.primitives.Scale(frame.left.cols));
    std::vector<LineSegment3D> bridges =
        BridgeContourGaps(frame, r.segments, options.contours, offset);
    r.segments.insert(r.segments.end(), bridges.begin(), bridges.end());
    timer.Done("bridges");
  }
  std::vector<std::array<int, 2>> chain_links;
  r.contours = BuildContours(r.segments, options.contours,
                             options.edge_links.record ? &chain_links : nullptr);
  RefineAlongContours(r.contours, options.contours, r.segments);
  timer.Done("contours");
  r.contour_pairs = FindContourPairs(r.contours, r.segments, frame.rig, options.relations);
  timer.Done("relations");
  if (options.edge_links.record) {
    // Segment positions and 2D orientations, which the links are decided on, are as
    // BuildContours saw them (RefineAlongContours changes 3D directions only).
    r.links = RecordEdgeLinkDecisions(r.segments, r.contours, chain_links, frame.rig,
                                      options.contours, options.relations);
    timer.Done("link records");
  }
  return r;
}

nlohmann::json EdgeHierarchyToJson(const EdgeBranchResult& r) {
  nlohmann::json kinds = nlohmann::json::array();
  for (IntrinsicDimension d :
       {IntrinsicDimension::kI0D, IntrinsicDimension::kI1D, IntrinsicDimension::kI2D}) {
    kinds.push_back(ToString(d));  // indexed by the kind column
  }
  nlohmann::json segments = nlohmann::json::array();
  for (const auto& s : r.segments) {
    segments.push_back({{"position", Vec(s.position)},
                        {"direction", Vec(s.direction)},
                        {"direction_stereo", Vec(s.direction_stereo)},
                        {"position_left", {s.position_left.x(), s.position_left.y()}},
                        {"orientation_left", s.orientation_left},
                        {"length", s.length},
                        {"disparity", s.disparity},
                        {"confidence", s.confidence},
                        {"depth_sigma", s.depth_sigma},
                        {"phase", s.phase},
                        {"left_primitive", s.left_index},
                        {"right_primitive", s.right_index},
                        {"colour_left", Vec(s.colour_left)},
                        {"colour_middle", Vec(s.colour_middle)},
                        {"colour_right", Vec(s.colour_right)}});
  }
  nlohmann::json contours = nlohmann::json::array();
  for (const auto& c : r.contours) {
    nlohmann::json poly = nlohmann::json::array();
    for (const auto& p : c.polyline) poly.push_back(Vec(p));
    contours.push_back({{"id", c.id.value},
                        {"segments", c.segments},
                        {"polyline", poly},
                        {"centre", Vec(c.centre)},
                        {"direction", Vec(c.direction)},
                        {"length", c.length},
                        {"confidence", c.confidence},
                        {"colour_left", Vec(c.colour_left)},
                        {"colour_middle", Vec(c.colour_middle)},
                        {"colour_right", Vec(c.colour_right)}});
  }
  nlohmann::json pairs = nlohmann::json::array();
  for (const auto& p : r.contour_pairs) {
    pairs.push_back({{"a", p.a.value},
                     {"b", p.b.value},
                     {"coplanarity_angle_deg", p.coplanarity_angle * kRadToDeg},
                     {"colour_distance", p.colour_distance},
                     {"normal", Vec(p.normal)},
                     {"on_table", p.on_table}});
  }
  return {{"primitives2d",
           {{"columns", kPrimitiveColumns},
            {"kinds", std::move(kinds)},
            {"left", PrimitiveRows(r.left)},
            {"right", PrimitiveRows(r.right)}}},
          {"segments3d", segments},
          {"contours", contours},
          {"contour_pairs", pairs}};
}

}  // namespace ecvgrasp
