// SPDX-License-Identifier: MIT
#include "render/osmesa/report_views.h"

#include <algorithm>

namespace ecvgrasp {

Eigen::AlignedBox3d FeatureFocus(const std::vector<Layer3D>& layers) {
  std::vector<double> xs, ys, zs;
  auto add = [&](const Eigen::Vector3f& p) {
    xs.push_back(p.x());
    ys.push_back(p.y());
    zs.push_back(p.z());
  };
  for (const Layer3D& l : layers) {
    if (!l.with_backdrop) continue;  // the scene layer is not a feature layer
    for (const TriangleBatch& b : l.draw.triangles()) {
      for (const Eigen::Vector3f& p : b.positions) add(p);
    }
    for (const LineBatch& b : l.draw.lines()) {
      for (const Eigen::Vector3f& p : b.positions) add(p);
    }
  }
  Eigen::AlignedBox3d box;
  if (xs.empty()) return box;
  auto quantile = [](std::vector<double>& v, double q) {
    const size_t k = static_cast<size_t>(q * static_cast<double>(v.size() - 1));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    return v[k];
  };
  box.min() = Eigen::Vector3d(quantile(xs, 0.05), quantile(ys, 0.05), quantile(zs, 0.05));
  box.max() = Eigen::Vector3d(quantile(xs, 0.95), quantile(ys, 0.95), quantile(zs, 0.95));
  return box;
}

std::vector<ReportLayer> RenderReportLayers3D(const std::vector<Layer3D>& layers,
                                              const DrawList& backdrop,
                                              const std::vector<InspectionView>& views,
                                              InspectionRenderer& renderer) {
  std::vector<ReportLayer> out;
  for (const Layer3D& layer : layers) {
    ReportLayer r;
    r.id = layer.id;
    r.title = layer.title;
    r.branch = layer.branch;
    r.caption = layer.caption;
    r.counts = layer.counts;
    DrawList draw;
    if (layer.with_backdrop) draw.Append(backdrop);
    draw.Append(layer.draw);
    for (const InspectionView& view : views) {
      r.views.push_back({view.id, view.title, renderer.Render(draw, view)});
    }

    out.push_back(std::move(r));
  }
  return out;
}

ExportNode ExportTree(const std::string& name, const std::vector<Layer3D>& layers) {
  ExportNode root;
  root.name = name;
  for (const Layer3D& layer : layers) {
    ExportNode node;
    node.name = layer.title;
    if (layer.export_parts.empty()) {
      node.draw = layer.draw;
    } else {
      node.children = layer.export_parts;
    }
    root.children.push_back(std::move(node));
  }
  return root;
}

}  // namespace ecvgrasp
