// SPDX-License-Identifier: MIT
#include "render/overlay/edge_layers.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "render/overlay/draw_util.h"

namespace ecvgrasp {
namespace {

// Sub-pixel drawing: OpenCV's shift parameter with 4 fractional bits.
constexpr int kShift = 4;
cv::Point Fixed(const Eigen::Vector2d& p) {
  return {static_cast<int>(std::lround(p.x() * (1 << kShift))),
          static_cast<int>(std::lround(p.y() * (1 << kShift)))};
}

void Bar(cv::Mat& image, const Eigen::Vector2d& centre, const Eigen::Vector2d& half,
         const cv::Scalar& colour, int thickness) {
  cv::line(image, Fixed(centre - half), Fixed(centre + half), colour, thickness, cv::LINE_AA,
           kShift);
}

// Depth colour map: near = red, far = blue (OpenCV's JET reversed over [z_near, z_far]).
cv::Scalar DepthColour(double z, double z_near, double z_far) {
  const double t = std::clamp((z - z_near) / std::max(1e-6, z_far - z_near), 0.0, 1.0);
  cv::Mat v(1, 1, CV_8UC1, cv::Scalar(static_cast<int>(std::lround(255 * (1 - t)))));
  cv::Mat c;
  cv::applyColorMap(v, c, cv::COLORMAP_JET);
  const cv::Vec3b b = c.at<cv::Vec3b>(0, 0);
  return {static_cast<double>(b[0]), static_cast<double>(b[1]), static_cast<double>(b[2])};
}

// An edge-branch layer over a dimmed copy of `image`, counts still to fill in.
ReportLayer NewLayer(std::string id, std::string title, std::string caption, const cv::Mat& image) {
  ReportLayer layer;
  layer.id = std::move(id);
  layer.title = std::move(title);
  layer.branch = "edges";
  layer.caption = std::move(caption);
  layer.image = DimmedBackground(image);
  return layer;
}

ReportLayer PrimitiveLayer(const cv::Mat& image, const std::vector<EdgePrimitive2D>& primitives,
                           const std::string& side) {
  ReportLayer layer = NewLayer(
      "edges-primitives-" + side, fmt::format("2D edge primitives ({} image)", side),
      "Each bar is a primitive along its edge, drawn in its on-edge colour; i1D (edge-like) "
      "bars are plain, i2D (corner/texture-like) ones carry a white ring.",
      image);
  long i1d = 0, i2d = 0;
  for (const EdgePrimitive2D& p : primitives) {
    const Eigen::Vector2d half = 0.5 * p.length * p.Tangent();
    // Brighten the on-edge colour a little so dark edges stay visible on the dim background.
    const cv::Scalar c = LinearRgbToBgr(p.colour_middle * 0.7f + Eigen::Vector3f::Constant(0.3f));
    Bar(layer.image, p.position, half, c, 2);
    if (p.kind == IntrinsicDimension::kI2D) {
      cv::circle(layer.image, Fixed(p.position), 3 << kShift, cv::Scalar(255, 255, 255), 1,
                 cv::LINE_AA, kShift);
      ++i2d;
    } else {
      ++i1d;
    }
  }
  layer.counts = {{"primitives", static_cast<long>(primitives.size())}, {"i1D", i1d}, {"i2D", i2d}};
  return layer;
}

}  // namespace

std::vector<ReportLayer> DrawEdgeLayers(const StereoFrame& frame, const EdgeBranchResult& r) {
  std::vector<ReportLayer> layers;
  layers.push_back(PrimitiveLayer(frame.left, r.left, "left"));
  layers.push_back(PrimitiveLayer(frame.right, r.right, "right"));
  const PinholeCamera& cam = frame.rig.camera;

  // Matched segments coloured by depth, drawn as their left primitive's bar.
  {
    double z_near = 1e9, z_far = 0;
    for (const LineSegment3D& s : r.segments) {
      z_near = std::min(z_near, s.position.z());
      z_far = std::max(z_far, s.position.z());
    }
    if (r.segments.empty()) z_near = z_far = 0;
    ReportLayer layer = NewLayer(
        "edges-segments", "3D line segments (matched primitives)",
        fmt::format("Matched primitives in the left image coloured by depth: red {:.2f} m (near) "
                    "to blue {:.2f} m (far).",
                    z_near, z_far),
        frame.left);
    for (const LineSegment3D& s : r.segments) {
      const Eigen::Vector2d p = cam.Project(s.position);
      const Eigen::Vector2d q = cam.Project(s.position + 0.5 * s.length * s.direction);
      Bar(layer.image, p, q - p, DepthColour(s.position.z(), z_near, z_far), 2);
    }
    long in_contours = 0;
    for (const Contour& c : r.contours) in_contours += static_cast<long>(c.segments.size());
    layer.counts = {{"segments", static_cast<long>(r.segments.size())},
                    {"in contours", in_contours}};
    layers.push_back(std::move(layer));
  }

  auto draw_contour = [&](cv::Mat& image, const Contour& c, const cv::Scalar& colour,
                          int thickness) {
    std::vector<cv::Point> pts;
    for (const Eigen::Vector3d& p : c.polyline) pts.push_back(Fixed(cam.Project(p)));
    cv::polylines(image, pts, false, colour, thickness, cv::LINE_AA, kShift);
    if (!pts.empty()) {
      cv::circle(image, pts.front(), 3 << kShift, colour, cv::FILLED, cv::LINE_AA, kShift);
      cv::circle(image, pts.back(), 3 << kShift, colour, cv::FILLED, cv::LINE_AA, kShift);
    }
  };
  {
    ReportLayer layer = NewLayer("edges-contours", "Contours",
                                 "Each contour's fitted 3D polyline projected into the left image "
                                 "in its own colour, dots at its two ends.",
                                 frame.left);
    long points = 0;
    for (const Contour& c : r.contours) {
      draw_contour(layer.image, c, DistinctColour(c.id.value), 2);
      points += static_cast<long>(c.polyline.size());
    }
    layer.counts = {{"contours", static_cast<long>(r.contours.size())},
                    {"polyline points", points}};
    layers.push_back(std::move(layer));
  }
  {
    ReportLayer layer = NewLayer(
        "edges-contour-pairs", "Coplanar co-coloured contour pairs",
        "Each pair in its own colour: both contours and a thin line joining their centres. "
        "Pairs with a contour on the table plane (never grasped) are drawn dim and thin.",
        frame.left);
    std::vector<const Contour*> by_id(r.contours.size(), nullptr);
    for (const Contour& c : r.contours) {
      if (c.id.value >= 0 && c.id.value < static_cast<int>(by_id.size())) by_id[c.id.value] = &c;
    }
    int k = 0;
    long on_table = 0;
    // Table pairs first, so the object pairs are drawn over them.
    std::vector<const ContourPair*> order;
    for (const ContourPair& p : r.contour_pairs) {
      if (p.on_table) order.push_back(&p);
    }
    for (const ContourPair& p : r.contour_pairs) {
      if (!p.on_table) order.push_back(&p);
    }
    for (const ContourPair* pp : order) {
      const ContourPair& p = *pp;
      const Contour* a = p.a.value < static_cast<int>(by_id.size()) ? by_id[p.a.value] : nullptr;
      const Contour* b = p.b.value < static_cast<int>(by_id.size()) ? by_id[p.b.value] : nullptr;
      if (!a || !b) continue;
      if (p.on_table) {
        ++on_table;
        const cv::Scalar dim(90, 90, 90);
        draw_contour(layer.image, *a, dim, 1);
        draw_contour(layer.image, *b, dim, 1);
        continue;
      }
      const cv::Scalar colour = DistinctColour(k++);
      draw_contour(layer.image, *a, colour, 2);
      draw_contour(layer.image, *b, colour, 2);
      cv::line(layer.image, Fixed(cam.Project(a->centre)), Fixed(cam.Project(b->centre)), colour, 1,
               cv::LINE_AA, kShift);
    }
    layer.counts = {{"pairs", static_cast<long>(r.contour_pairs.size())},
                    {"on the table", on_table}};
    layers.push_back(std::move(layer));
  }
  return layers;
}

}  // namespace ecvgrasp
