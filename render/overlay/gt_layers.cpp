// SPDX-License-Identifier: MIT
#include "render/overlay/gt_layers.h"

#include <fmt/format.h>

#include <opencv2/imgproc.hpp>

#include "render/overlay/draw_util.h"

namespace ecvgrasp {

std::vector<ReportLayer> DrawGroundTruthLayers(const StereoFrame& frame) {
  std::vector<ReportLayer> layers;
  const GroundTruth& gt = frame.gt;
  if (gt.empty()) return layers;

  // Depth: near = red end of TURBO, far = blue end; nothing = black.
  const cv::Mat valid = gt.depth > 0;
  double zmin = 0, zmax = 0;
  cv::minMaxLoc(gt.depth, &zmin, &zmax, nullptr, nullptr, valid);
  cv::Mat scaled;
  const double span = std::max(zmax - zmin, 1e-6);
  gt.depth.convertTo(scaled, CV_8U, -255.0 / span, 255.0 * zmax / span);
  cv::Mat depth_vis;
  cv::applyColorMap(scaled, depth_vis, cv::COLORMAP_TURBO);
  depth_vis.setTo(cv::Scalar::all(0), ~valid);
  const long valid_px = cv::countNonZero(valid);
  layers.push_back({"gt-depth",
                    "Depth",
                    "ground truth",
                    fmt::format("Left-camera z from {:.3f} m (red) to {:.3f} m (blue); black: "
                                "nothing.",
                                zmin, zmax),
                    depth_vis,
                    {{"pixels with depth", valid_px}}});

  // Ids: 0 black, table grey, objects distinct colours.
  cv::Mat ids_vis(gt.ids.size(), CV_8UC3, cv::Scalar::all(0));
  int max_id = 0;
  for (int r = 0; r < gt.ids.rows; ++r) {
    const uint16_t* in = gt.ids.ptr<uint16_t>(r);
    cv::Vec3b* out = ids_vis.ptr<cv::Vec3b>(r);
    for (int c = 0; c < gt.ids.cols; ++c) {
      if (in[c] == 0) continue;
      max_id = std::max<int>(max_id, in[c]);
      const cv::Scalar col = in[c] == 1 ? cv::Scalar(110, 110, 110) : DistinctColour(in[c] - 2);
      out[c] = cv::Vec3b(static_cast<uchar>(col[0]), static_cast<uchar>(col[1]),
                         static_cast<uchar>(col[2]));
    }
  }
  layers.push_back({"gt-ids",
                    "Object ids",
                    "ground truth",
                    "Grey: table (id 1); one colour per object (id = object index + 2); black: "
                    "nothing.",
                    ids_vis,
                    {{"objects visible", std::max(0, max_id - 1)}}});

  // Normals: (n + 1) / 2 as RGB, camera frame.
  cv::Mat normals_vis;
  gt.normals.convertTo(normals_vis, CV_8UC3, 127.5, 127.5);
  cv::cvtColor(normals_vis, normals_vis, cv::COLOR_RGB2BGR);
  normals_vis.setTo(cv::Scalar::all(0), ~valid);
  layers.push_back({"gt-normals",
                    "Normals",
                    "ground truth",
                    "Left-camera-frame unit normals as colour: red = x (right), green = y (down), "
                    "blue = z (forward), each mapped from [-1, 1] to [0, 255].",
                    normals_vis,
                    {}});
  // Flat false colours: exact and smaller as PNG.
  for (ReportLayer& l : layers) l.lossless = true;
  return layers;
}

}  // namespace ecvgrasp
