// SPDX-License-Identifier: MIT
#include "core/texture/surface_truth.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace ecvgrasp {

SurfacesTruth ComputeSurfacesTruth(const std::vector<Texlet>& texlets,
                                   const std::vector<Surfling>& surflings,
                                   const std::vector<Surface>& surfaces, const cv::Mat& ids,
                                   int min_texlets) {
  SurfacesTruth out;
  std::vector<int> texlet_gt(texlets.size(), 0);
  for (const Texlet& t : texlets) {
    const int u = std::clamp(static_cast<int>(std::lround(t.pixel.x())), 0, ids.cols - 1);
    const int v = std::clamp(static_cast<int>(std::lround(t.pixel.y())), 0, ids.rows - 1);
    texlet_gt[t.id.value] = ids.at<std::uint16_t>(v, u);
  }
  for (const Surface& f : surfaces) {
    std::map<int, int> votes;
    int n = 0;
    for (SurflingId s : f.surflings) {
      for (TexletId id : surflings[s.value].texlets) {
        ++votes[texlet_gt[id.value]];
        ++n;
      }
    }
    SurfaceTruth truth;
    for (const auto& [id, count] : votes) {
      if (count > truth.majority) truth.gt_id = id, truth.majority = count;
    }
    truth.purity = n > 0 ? static_cast<double>(truth.majority) / n : 0.0;
    if (n >= min_texlets) ++out.surfaces_per_object[truth.gt_id];
    for (SurflingId s : f.surflings) {
      for (TexletId id : surflings[s.value].texlets) {
        if (texlet_gt[id.value] != truth.gt_id) out.foreign_texlets.push_back(id.value);
      }
    }
    out.surfaces.push_back(truth);
  }
  std::sort(out.foreign_texlets.begin(), out.foreign_texlets.end());
  return out;
}

}  // namespace ecvgrasp
