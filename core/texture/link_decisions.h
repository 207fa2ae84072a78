// SPDX-License-Identifier: MIT
// Why surfaces split or merge (issue 14): every texlet link and every surfling link the texture
// branch considered, with its fate (kept, or the test that cut it) and the measured values next
// to the options' thresholds. Recorded after the branch ran, from the same test functions the
// branch decides by (TestTexletLink, TestSurflingLink), so a record cannot disagree with the
// hierarchy.
#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/common/options.h"
#include "core/geometry/camera.h"
#include "core/texture/ids.h"
#include "core/texture/surface.h"
#include "core/texture/surfling.h"
#include "core/texture/texlet.h"

namespace ecvgrasp {

struct LinkRecordOptions {
  // Records every link decision (links.json beside hierarchy.json, the links layer and the
  // surface inspector of the scene page); off saves ~1 MB per scene.
  bool record = true;

  template <class V>
  void Visit(V&& v) {
    v("record", record, "record every texlet and surfling link decision (links.json)");
  }
  void Check() const {}
};

// A link's fate. Texlet links: the 3D tests (distance, normal angle, step, in that order), then
// a seam between touching objects, then colour (kept in 3D but not pooled into one surfling
// pool). Surfling links: normal angle, plane distance, step.
enum class LinkFate : std::uint8_t {
  kKept = 0,
  kDistance,
  kNormalAngle,
  kStep,
  kSeam,
  kColour,
  kPlaneDistance,
};
constexpr int kLinkFates = 7;
// "kept", "distance", "normal angle", "step", "seam", "colour", "plane distance".
const char* ToString(LinkFate f);

struct TexletLinkDecision {
  TexletId a, b;  // grid neighbours, a < b
  LinkFate fate = LinkFate::kKept;
  TexletLinkMeasure measure;
  double delta_e = 0;  // CIELAB Delta E (CIE76) of the two texlets' colours
};

struct SurflingLinkDecision {
  SurflingId a, b;  // neighbouring surflings (NeighbouringSurflings), a < b
  LinkFate fate = LinkFate::kKept;
  SurflingLinkMeasure measure;
};

struct LinkDecisions {
  bool recorded = false;
  std::vector<TexletLinkDecision> texlet_links;      // sorted by (a, b)
  std::vector<SurflingLinkDecision> surfling_links;  // sorted by (a, b)
  // The options the links were decided with (their thresholds).
  TexletOptions texlet_options;
  SurflingOptions surfling_options;
  SurfaceOptions surface_options;
  std::array<long, kLinkFates> TexletCounts() const;
  std::array<long, kLinkFates> SurflingCounts() const;
};

// Records the decisions of a finished hierarchy: `texlets` with their final 3D links (after
// the seams' cuts), surflings and surfaces built with these options.
LinkDecisions RecordLinkDecisions(const std::vector<Texlet>& texlets,
                                  const std::vector<Surfling>& surflings, const HexGrid& grid,
                                  const StereoRig& rig, const TexletOptions& texlet_options,
                                  const SurflingOptions& surfling_options,
                                  const SurfaceOptions& surface_options);

// links.json: {"format": "ecvgrasp-links/1", "fates": [names by code], "thresholds": {fate:
// {"option", "value"}} per link kind, "counts" per kind and fate, and per kind "columns" with
// "rows": one string per link, space-separated values in column order (compact: ~30 bytes a
// link). Values rounded to 0.01.
nlohmann::json LinkDecisionsToJson(const LinkDecisions& d);

}  // namespace ecvgrasp
