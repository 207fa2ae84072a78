// SPDX-License-Identifier: MIT
// Link decisions (issue 14): the records agree with the hierarchy they explain, and on a folded
// card whose two faces meet at a known angle the links cut between the faces carry that angle
// and the reason "normal angle".
#include "core/texture/link_decisions.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/edges/edge_branch.h"
#include "core/texture/texture_branch.h"
#include "core/texture/union_find.h"
#include "tests/texture/texture_case.h"
#include "tests/texture/texture_scenes.h"

namespace ecvgrasp {
namespace {

using testing::GetTextureCase;
using testing::TextureCase;

std::vector<std::vector<double>> Rows(const nlohmann::json& kind) {
  std::vector<std::vector<double>> rows;
  for (const auto& r : kind.at("rows")) {
    std::istringstream in(r.get<std::string>());
    std::vector<double> v;
    double x;
    while (in >> x) v.push_back(x);
    rows.push_back(v);
  }
  return rows;
}

int FateCode(const nlohmann::json& links, const std::string& name) {
  const auto& fates = links.at("fates");
  for (size_t i = 0; i < fates.size(); ++i) {
    if (fates[i] == name) return static_cast<int>(i);
  }
  return -1;
}

// Counted from hierarchy.json alone (cells, 3D links, surfling and surface ids), not from the
// records: every link the records name is considered once, the counts per reason add up to the
// links considered, the kept ones are the hierarchy's links, and the kept surfling links make
// exactly the hierarchy's surfaces.
void CheckAgainstHierarchy(const std::string& name) {
  SCOPED_TRACE(name);
  const TextureCase& c = GetTextureCase(name);
  const TextureBranchResult& r = c.result;
  ASSERT_TRUE(r.links.recorded);
  const nlohmann::json h = TextureHierarchyToJson(r);
  const nlohmann::json links = LinkDecisionsToJson(r.links);

  std::map<std::pair<int, int>, int> cell;
  for (const auto& t : h.at("texlets")) {
    cell[{t.at("grid")[0].get<int>(), t.at("grid")[1].get<int>()}] = t.at("id").get<int>();
  }
  long grid_pairs = 0, links3d = 0;
  for (const auto& t : h.at("texlets")) {
    const int row = t.at("grid")[0], col = t.at("grid")[1], id = t.at("id");
    for (int k = 0; k < kHexDirections; ++k) {
      int nr, nc;
      r.grid.Neighbour(row, col, k, nr, nc);
      const auto it = cell.find({nr, nc});
      if (it != cell.end() && it->second > id) ++grid_pairs;
    }
    links3d += static_cast<long>(t.at("neighbours").size());
  }
  links3d /= 2;

  const nlohmann::json& tl = links.at("texlet_links");
  long sum = 0;
  for (const auto& [fate, n] : tl.at("counts").items()) {
    if (fate != "considered") sum += n.get<long>();
  }
  EXPECT_EQ(tl.at("counts").at("considered").get<long>(), grid_pairs);
  EXPECT_EQ(sum, grid_pairs);
  const auto trows = Rows(tl);
  EXPECT_EQ(static_cast<long>(trows.size()), grid_pairs);
  const int kept = FateCode(links, "kept"), colour = FateCode(links, "colour");
  const int seam = FateCode(links, "seam");
  long kept_or_colour = 0, seam_cuts = 0;
  std::set<std::pair<int, int>> seen;
  for (const auto& row : trows) {
    ASSERT_EQ(row.size(), 7u);
    EXPECT_LT(row[0], row[1]);
    EXPECT_TRUE(seen.insert({static_cast<int>(row[0]), static_cast<int>(row[1])}).second);
    const int fate = static_cast<int>(row[2]);
    const auto& nb = h.at("texlets")[static_cast<int>(row[0])].at("neighbours");
    const bool linked = std::find(nb.begin(), nb.end(), static_cast<int>(row[1])) != nb.end();
    EXPECT_EQ(linked, fate == kept || fate == colour) << "texlets " << row[0] << "-" << row[1];
    kept_or_colour += fate == kept || fate == colour;
    seam_cuts += fate == seam;
  }
  EXPECT_EQ(kept_or_colour, links3d);
  EXPECT_EQ(seam_cuts, r.cut_links);

  // Surfling links: every kept one inside one surface; union-find over the kept ones gives the
  // hierarchy's surfaces exactly.
  const nlohmann::json& sl = links.at("surfling_links");
  const auto srows = Rows(sl);
  sum = 0;
  for (const auto& [fate, n] : sl.at("counts").items()) {
    if (fate != "considered") sum += n.get<long>();
  }
  EXPECT_EQ(sum, static_cast<long>(srows.size()));
  EXPECT_EQ(sl.at("counts").at("considered").get<long>(), static_cast<long>(srows.size()));
  const auto& surflings = h.at("surflings");
  internal::UnionFind uf(static_cast<int>(surflings.size()));
  for (const auto& row : srows) {
    ASSERT_EQ(row.size(), 6u);
    const int a = static_cast<int>(row[0]), b = static_cast<int>(row[1]);
    if (static_cast<int>(row[2]) != kept) continue;
    EXPECT_EQ(surflings[a].at("surface"), surflings[b].at("surface"));
    uf.Union(a, b);
  }
  EXPECT_EQ(uf.Groups().size(), h.at("surfaces").size());
}

TEST(LinkDecisions, CountsPerReasonAddUpToTheLinksConsideredAndMatchTheHierarchy) {
  CheckAgainstHierarchy("touching");
  CheckAgainstHierarchy("demo/double_touching");
}

TEST(LinkDecisions, EveryCutLinkExceedsItsThresholdAndEveryKeptLinkMeetsAll) {
  const TextureCase& c = GetTextureCase("demo/double_touching");
  const nlohmann::json links = LinkDecisionsToJson(c.result.links);
  const TexletOptions to;
  const SurfaceOptions so;
  constexpr double kRound = 0.005;  // values are written rounded to 0.01
  std::map<int, long> cut;
  for (const auto& row : Rows(links.at("texlet_links"))) {
    const LinkFate fate = static_cast<LinkFate>(static_cast<int>(row[2]));
    ++cut[static_cast<int>(fate)];
    if (fate == LinkFate::kDistance) {
      EXPECT_GT(row[3], to.link_max_spacings - kRound);
    }
    if (fate == LinkFate::kNormalAngle) {
      EXPECT_GT(row[4], to.link_max_angle_deg - kRound);
    }
    if (fate == LinkFate::kStep) {
      EXPECT_GT(row[5], to.link_max_step_spacings - kRound);
    }
    if (fate == LinkFate::kColour) {
      EXPECT_GT(row[6], SurflingOptions{}.colour_delta_e - kRound);
    }
    if (fate == LinkFate::kKept || fate == LinkFate::kColour || fate == LinkFate::kSeam) {
      EXPECT_LE(row[3], to.link_max_spacings + kRound);
      EXPECT_LE(row[4], to.link_max_angle_deg + kRound);
      EXPECT_LE(row[5], to.link_max_step_spacings + kRound);
    }
  }
  // The scene exercises every texlet test.
  for (LinkFate f : {LinkFate::kKept, LinkFate::kDistance, LinkFate::kNormalAngle, LinkFate::kStep,
                     LinkFate::kSeam, LinkFate::kColour}) {
    EXPECT_GT(cut[static_cast<int>(f)], 0) << ToString(f);
  }
  for (const auto& row : Rows(links.at("surfling_links"))) {
    const LinkFate fate = static_cast<LinkFate>(static_cast<int>(row[2]));
    if (fate == LinkFate::kNormalAngle) {
      EXPECT_GT(row[3], so.max_normal_angle_deg - kRound);
    }
    if (fate == LinkFate::kPlaneDistance) {
      EXPECT_GT(row[4], so.max_plane_distance_spacings - kRound);
    }
    if (fate == LinkFate::kStep) {
      EXPECT_GT(row[5], so.max_step_spacings - kRound);
    }
    if (fate == LinkFate::kKept) {
      EXPECT_LE(row[3], so.max_normal_angle_deg + kRound);
      EXPECT_LE(row[4], so.max_plane_distance_spacings + kRound);
      EXPECT_LE(row[5], so.max_step_spacings + kRound);
    }
  }
}

TEST(LinkDecisions, RecordingIsOptionalAndChangesNothingElse) {
  const TextureCase& c = GetTextureCase("touching");
  TextureBranchOptions off;
  off.links.record = false;
  const TextureBranchResult r =
      RunTextureBranch(c.frame, off, {&c.edges.segments, &c.edges.contours});
  EXPECT_FALSE(r.links.recorded);
  EXPECT_TRUE(r.links.texlet_links.empty());
  EXPECT_EQ(TextureHierarchyToJson(r).dump(), TextureHierarchyToJson(c.result).dump());
}

// The folded card: two faces whose true normals are 50 deg apart (above both the texlet links'
// 20 deg and the surfling links' 35 deg), seen from the default camera.
constexpr double kFoldDeg = 50.0;

struct Fold {
  StereoFrame frame;
  testing::FaceLabels faces;
  int face[2] = {0, 0};  // the two card faces' labels
};

const Fold& GetFold() {
  static const Fold fold = [] {
    Fold f;
    Scene scene = testing::TextureTestTable(testing::kTestWidth, testing::kTestHeight, 5);
    testing::AddLabelFold(scene, kFoldDeg, 0.12, 0.15, 0.0, 0.0, 4);
    f.frame = testing::RenderTextureScene(scene);
    f.faces = testing::LabelPlanarFaces(f.frame.gt);
    std::vector<std::pair<int, int>> big;  // (pixels, label) of the card's faces
    for (size_t i = 1; i < f.faces.face_id.size(); ++i) {
      if (f.faces.face_id[i] == 2 && f.faces.face_pixels[i] > 2000) {
        big.emplace_back(f.faces.face_pixels[i], static_cast<int>(i));
      }
    }
    std::sort(big.rbegin(), big.rend());
    if (big.size() >= 2) {
      f.face[0] = big[0].second;
      f.face[1] = big[1].second;
    }
    return f;
  }();
  return fold;
}

// The card face (0 or 1) at a texlet's pixel (the centroid of the pixels its 3D patch was fit
// to), or -1.
int FaceAt(const Fold& f, const Texlet& t) {
  const int u = static_cast<int>(std::lround(t.pixel.x()));
  const int v = static_cast<int>(std::lround(t.pixel.y()));
  const int l = f.faces.labels.at<int>(v, u);
  return l == f.face[0] ? 0 : l == f.face[1] ? 1 : -1;
}

// The surfling links between surflings wholly on either face: each cut by "normal angle" and
// measuring the fold's angle within 3 deg. Texlet links are no such witness: the cells along
// the ridge straddle it and fit a normal in between (links across measured 3-56 deg).
void CheckFold(const TextureBranchOptions& o, size_t min_links) {
  const Fold& f = GetFold();
  ASSERT_GT(f.face[0], 0);
  ASSERT_GT(f.face[1], 0);
  const double true_deg =
      std::acos(f.faces.face_normal[f.face[0]].dot(f.faces.face_normal[f.face[1]])) * 180 / M_PI;
  ASSERT_NEAR(true_deg, kFoldDeg, 1.0);  // the scene is what it says
  const EdgeBranchResult edges = RunEdgeBranch(f.frame, EdgeBranchOptions{});
  const TextureBranchResult r = RunTextureBranch(f.frame, o, {&edges.segments, &edges.contours});
  std::vector<int> surfling_face(r.surflings.size(), -1);
  for (const Surfling& s : r.surflings) {
    int face = -2;
    for (TexletId t : s.texlets) {
      const int tf = FaceAt(f, r.texlets[t.value]);
      face = (face == -2 || face == tf) ? tf : -1;
    }
    surfling_face[s.id.value] = face < 0 ? -1 : face;
  }
  std::vector<double> angles;
  long other_fate = 0;
  for (const SurflingLinkDecision& l : r.links.surfling_links) {
    const int fa = surfling_face[l.a.value], fb = surfling_face[l.b.value];
    if (fa < 0 || fb < 0 || fa == fb) continue;
    angles.push_back(l.measure.angle_deg);
    other_fate += l.fate != LinkFate::kNormalAngle;
  }
  std::cout << "fold surfling links across (deg):";
  for (double a : angles) std::cout << " " << a;
  std::cout << "\n";
  ASSERT_GE(angles.size(), min_links) << "surfling links between the two faces";
  EXPECT_EQ(other_fate, 0) << "of " << angles.size();
  for (double a : angles) EXPECT_NEAR(a, kFoldDeg, 3.0);
}

// With the default options the texlet links already separate the faces (no surflings wholly on
// either face touch across the ridge); with texlet links allowed across the fold
// (link_max_angle_deg 90) the surfling links are what separates them.
TEST(LinkDecisions, WithTexletLinksAcrossTheFoldItsSurflingLinksAreCutAtItsAngle) {
  TextureBranchOptions o;
  o.texlets.link_max_angle_deg = 90;
  CheckFold(o, 3);
}

}  // namespace
}  // namespace ecvgrasp
