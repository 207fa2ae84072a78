// SPDX-License-Identifier: MIT
// 3D layers for the scene report: each Layer3D rendered from every inspection view into a
// ReportLayer the page steps through, and the same layers as the scene's glTF tree.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "render/osmesa/gltf_export.h"
#include "render/osmesa/inspection_renderer.h"
#include "render/osmesa/layers_3d.h"
#include "render/overlay/layer.h"

namespace ecvgrasp {

// What the ring of views looks at when there is no scene: the 5th..95th percentile box of the
// feature layers' vertices (so a few far outliers or a large table do not shrink the objects).
// Empty when the layers draw nothing.
Eigen::AlignedBox3d FeatureFocus(const std::vector<Layer3D>& layers);

// Every layer seen from every view, as report layers (id, title, caption, counts from the
// layer; one ReportView per view). `backdrop` is drawn under the layers that ask for it.
std::vector<ReportLayer> RenderReportLayers3D(const std::vector<Layer3D>& layers,
                                              const DrawList& backdrop,
                                              const std::vector<InspectionView>& views,
                                              InspectionRenderer& renderer);

// The glTF tree of a scene: a root named `name` with one child per layer (its export parts, or
// its draw list), named by the layer's title.
ExportNode ExportTree(const std::string& name, const std::vector<Layer3D>& layers);

}  // namespace ecvgrasp
