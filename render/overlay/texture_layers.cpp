// SPDX-License-Identifier: MIT
#include "render/overlay/texture_layers.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "render/overlay/draw_util.h"

namespace ecvgrasp {

namespace {

constexpr int kShift = 4;  // fixed-point bits for sub-pixel drawing
constexpr double kOne = 1 << kShift;

cv::Point Fixed(const Eigen::Vector2d& p) {
  return cv::Point(static_cast<int>(std::lround(p.x() * kOne)),
                   static_cast<int>(std::lround(p.y() * kOne)));
}

void FillHex(cv::Mat& img, const HexGrid& grid, const Texlet& t, const cv::Scalar& colour) {
  std::vector<cv::Point> pts;
  for (const Eigen::Vector2d& c : grid.Polygon(t.grid_row, t.grid_col)) pts.push_back(Fixed(c));
  cv::fillConvexPoly(img, pts, colour, cv::LINE_AA, kShift);
}

bool ProjectLeft(const StereoRig& rig, const Eigen::Vector3d& p, Eigen::Vector2d& px) {
  if (!(p.z() > 1e-6)) return false;
  px = rig.camera.Project(p);
  return px.allFinite();
}

int Thickness(const cv::Mat& img) { return std::max(1, img.cols / 640); }

ReportLayer DisparityLayer(const StereoFrame& frame, const TextureBranchResult& r) {
  const cv::Mat& d = r.disparity;
  double lo = std::numeric_limits<double>::max(), hi = -lo;
  long valid = 0;
  for (int y = 0; y < d.rows; ++y) {
    for (int x = 0; x < d.cols; ++x) {
      const float v = d.at<float>(y, x);
      if (!std::isfinite(v)) continue;
      lo = std::min(lo, static_cast<double>(v));
      hi = std::max(hi, static_cast<double>(v));
      ++valid;
    }
  }
  cv::Mat grey(d.size(), CV_8UC1, cv::Scalar(0));
  const double span = hi > lo ? hi - lo : 1.0;
  for (int y = 0; y < d.rows; ++y) {
    for (int x = 0; x < d.cols; ++x) {
      const float v = d.at<float>(y, x);
      if (std::isfinite(v))
        grey.at<uchar>(y, x) = cv::saturate_cast<uchar>(255.0 * (v - lo) / span);
    }
  }
  cv::Mat colour;
  cv::applyColorMap(grey, colour, cv::COLORMAP_TURBO);
  for (int y = 0; y < d.rows; ++y) {
    for (int x = 0; x < d.cols; ++x) {
      if (!std::isfinite(d.at<float>(y, x))) colour.at<cv::Vec3b>(y, x) = cv::Vec3b(0, 0, 0);
    }
  }
  ReportLayer layer;
  layer.id = "texture-disparity";
  layer.lossless = true;  // a flat colour map: exact and smaller as PNG
  layer.title = "Dense disparity (SGBM)";
  layer.branch = "texture";
  const long total = static_cast<long>(d.total());
  layer.caption =
      valid > 0
          ? fmt::format(
                "Disparity {:.1f} px (blue, far) to {:.1f} px (red, near); black = no "
                "match. Searched {}..{} px from disparity.z_min/z_max; holes: "
                "disparity.uniqueness, lr_max_diff, speckle_window, block_size.",
                lo, hi, r.disparity_range.min_disparity,
                r.disparity_range.min_disparity + r.disparity_range.num_disparities - 1)
          : fmt::format("No pixel matched (black). Searched {}..{} px from disparity.z_min/z_max.",
                        r.disparity_range.min_disparity,
                        r.disparity_range.min_disparity + r.disparity_range.num_disparities - 1);
  layer.image = colour;
  layer.counts = {{"valid pixels", valid}, {"invalid pixels", total - valid}};
  (void)frame;
  return layer;
}

ReportLayer TexletLayer(const StereoFrame& frame, const TextureBranchResult& r) {
  cv::Mat img = DimmedBackground(frame.left);
  long on_table = 0, links = 0;
  for (const Texlet& t : r.texlets) {
    FillHex(img, r.grid, t, LinearRgbToBgr(t.colour));
    on_table += t.on_table ? 1 : 0;
    links += static_cast<long>(t.neighbours.size());
  }
  ReportLayer layer;
  layer.id = "texture-texlets";
  layer.title = "3D texlets";
  layer.branch = "texture";
  layer.caption =
      "Hexagonal cells with a 3D patch, filled in their mean colour; missing cells had too few "
      "matched pixels. Options: texlets.cell_radius, min_valid_fraction, inlier_tolerance; "
      "3D links: texlets.link_max_spacings, link_max_angle_deg.";
  layer.image = img;
  layer.counts = {{"texlets", static_cast<long>(r.texlets.size())},
                  {"3D links", links / 2},
                  {"on table", on_table},
                  {"grid cells", static_cast<long>(r.grid.rows) * r.grid.cols}};
  return layer;
}

std::vector<cv::Point> SurflingQuad(const StereoRig& rig, const Surfling& s) {
  std::vector<cv::Point> pts;
  const Eigen::Vector3d a = 0.5 * s.length * s.major_axis, b = 0.5 * s.width * s.minor_axis();
  const Eigen::Vector3d corners[4] = {s.centre - a - b, s.centre + a - b, s.centre + a + b,
                                      s.centre - a + b};
  for (const Eigen::Vector3d& corner : corners) {
    Eigen::Vector2d px;
    if (!ProjectLeft(rig, corner, px)) return {};
    pts.push_back(Fixed(px));
  }
  return pts;
}

ReportLayer SurflingLayer(const StereoFrame& frame, const TextureBranchResult& r) {
  cv::Mat img = DimmedBackground(frame.left);
  for (const Surfling& s : r.surflings) {
    const std::vector<cv::Point> quad = SurflingQuad(frame.rig, s);
    if (quad.empty()) continue;
    cv::fillConvexPoly(img, quad, LinearRgbToBgr(s.colour), cv::LINE_AA, kShift);
    cv::polylines(img, quad, true, cv::Scalar(20, 20, 20), 1, cv::LINE_AA, kShift);
  }
  long pools = 0;
  for (const Surfling& s : r.surflings) pools = std::max(pools, static_cast<long>(s.pool) + 1);
  long pooled = 0;
  for (const Texlet& t : r.texlets) pooled += t.surfling.valid() ? 1 : 0;
  ReportLayer layer;
  layer.id = "texture-surflings";
  layer.title = "Surflings";
  layer.branch = "texture";
  layer.caption =
      "Each surfling as its fitted rectangle (length x width along its principal axes) in its "
      "mean colour. Colour pools: surflings.colour_delta_e; sizes: surflings.target_texlets, "
      "min_texlets (smaller pools dropped), max_texlets.";
  layer.image = img;
  layer.counts = {{"surflings", static_cast<long>(r.surflings.size())},
                  {"texlets in surflings", pooled},
                  {"texlets dropped", static_cast<long>(r.texlets.size()) - pooled}};
  return layer;
}

// Fills each surface's texlet cells: distinct colours, the table grey with a hatch.
cv::Mat SurfacePaint(const StereoFrame& frame, const TextureBranchResult& r, double alpha) {
  cv::Mat base = DimmedBackground(frame.left);
  cv::Mat paint = base.clone();
  cv::Mat table_mask(base.size(), CV_8UC1, cv::Scalar(0));
  for (const Texlet& t : r.texlets) {
    if (!t.surfling.valid()) continue;
    const Surface& f = r.surfaces[r.surflings[t.surfling.value].surface.value];
    if (f.is_table) {
      FillHex(paint, r.grid, t, cv::Scalar(150, 150, 150));
      FillHex(table_mask, r.grid, t, cv::Scalar(255));
    } else {
      FillHex(paint, r.grid, t, DistinctColour(f.id.value));
    }
  }
  cv::Mat hatch = paint.clone();
  const int step = std::max(6, base.cols / 100);
  for (int x = -base.rows; x < base.cols; x += step) {
    cv::line(hatch, {x, 0}, {x + base.rows, base.rows}, cv::Scalar(90, 90, 90), 1, cv::LINE_AA);
  }
  hatch.copyTo(paint, table_mask);
  cv::Mat out;
  cv::addWeighted(paint, alpha, base, 1 - alpha, 0, out);
  return out;
}

ReportLayer SurfaceLayer(const StereoFrame& frame, const TextureBranchResult& r) {
  long table = 0, on_table = 0;
  for (const Surface& f : r.surfaces) {
    table += f.is_table ? 1 : 0;
    on_table += f.on_table && !f.is_table ? 1 : 0;
  }
  ReportLayer layer;
  layer.id = "texture-surfaces";
  layer.lossless = true;  // report --compare redraws it and must match it pixel for pixel
  layer.title = "Surfaces";
  layer.branch = "texture";
  layer.caption =
      "One colour per surface (grey hatch: the table). Surflings join a surface by position and "
      "orientation only: surfaces.max_normal_angle_deg, max_plane_distance_spacings, "
      "max_step_spacings; table: "
      "table.on_table_tolerance, use_calibration. White lines: seams between touching objects, "
      "found on the edge branch's contours, across which no surface grows (seams.*).";
  layer.image = SurfacePaint(frame, r, 0.85);
  // Seams: where texlet links were cut between touching objects.
  for (const Seam& s : r.seams) {
    cv::line(layer.image, cv::Point2d(s.a.x(), s.a.y()), cv::Point2d(s.b.x(), s.b.y()),
             cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
  }
  layer.counts = {{"surfaces", static_cast<long>(r.surfaces.size())},
                  {"table surfaces", table},
                  {"other surfaces on the table plane", on_table},
                  {"seams", static_cast<long>(r.seams.size())}};
  return layer;
}

ReportLayer BoundaryLayer(const StereoFrame& frame, const TextureBranchResult& r) {
  cv::Mat img = SurfacePaint(frame, r, 0.35);
  const int th = Thickness(img);
  long boundary = 0, corners = 0;
  for (const Surfling& s : r.surflings) {
    if (!s.boundary) continue;
    ++boundary;
    corners += s.corner ? 1 : 0;
    Eigen::Vector2d c, tip;
    const double arrow = std::max(0.6 * std::max(s.length, s.width), 0.008);  // m
    if (!ProjectLeft(frame.rig, s.centre, c) ||
        !ProjectLeft(frame.rig, s.centre + arrow * s.boundary_direction, tip)) {
      continue;
    }
    const cv::Scalar colour = s.on_table ? cv::Scalar(120, 120, 120) : cv::Scalar(40, 40, 255);
    cv::arrowedLine(img, Fixed(c), Fixed(tip), colour, th, cv::LINE_AA, kShift, 0.3);
    if (s.corner)
      cv::circle(img, Fixed(c), 4 * th * static_cast<int>(kOne), {0, 255, 255}, th, cv::LINE_AA,
                 kShift);
  }
  ReportLayer layer;
  layer.id = "texture-boundaries";
  layer.title = "Boundary surflings";
  layer.branch = "texture";
  layer.caption =
      "Arrows: outward in-plane directions of boundary surflings (red; grey on the table), "
      "yellow rings: corners (surfaces.corner_angle_deg). Boundaries follow the surfaces.";
  layer.image = img;
  layer.counts = {{"boundary surflings", boundary}, {"corners", corners}};
  return layer;
}

}  // namespace

std::vector<ReportLayer> DrawTextureLayers(const StereoFrame& frame, const TextureBranchResult& r) {
  return {DisparityLayer(frame, r), TexletLayer(frame, r), SurflingLayer(frame, r),
          SurfaceLayer(frame, r), BoundaryLayer(frame, r)};
}

ReportLayer DrawSurfacesLayer(const StereoFrame& frame, const TextureBranchResult& r) {
  return SurfaceLayer(frame, r);
}

}  // namespace ecvgrasp
