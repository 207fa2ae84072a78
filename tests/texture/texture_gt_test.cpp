// SPDX-License-Identifier: MIT
// The texture branch against the renderer's ground truth on rendered table-top scenes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <set>

#include "core/geometry/plane.h"
#include "render/overlay/texture_layers.h"
#include "tests/testing/test_paths.h"
#include "tests/texture/texture_case.h"

namespace ecvgrasp::testing {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

double Median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Saves the layers so a failure can be looked at.
void SaveLayers(const TextureCase& c, const std::string& name, const std::filesystem::path& dir) {
  cv::imwrite((dir / (name + "-left.png")).string(), c.frame.left);
  for (const ReportLayer& l : DrawTextureLayers(c.frame, c.result)) {
    cv::imwrite((dir / (name + "-" + l.id + ".png")).string(), l.image);
  }
}

const std::vector<std::string> kScenes = {"standing_box", "can", "lying_box", "touching"};
// The embedded demo suite, loaded from scenes/demo exactly as `ecvgrasp demo` loads it.
const std::vector<std::string> kDemoScenes = {"demo/single_standing", "demo/single_lying",
                                              "demo/double_apart", "demo/double_touching"};
// Scenes whose surfaces are checked face by face: every scene with boxes.
const std::vector<std::string> kFaceScenes = {
    "standing_box",         "lying_box",         "touching",
    "demo/single_standing", "demo/single_lying", "demo/double_apart",
    "demo/double_touching"};

// Majority GT face label of a surfling's texlets and the fraction that carries it.
int SurflingFace(const TextureCase& c, const Surfling& s, double* purity) {
  std::map<int, int> count;
  for (TexletId t : s.texlets) ++count[c.texlet_face[t.value]];
  int best = 0, best_n = 0;
  for (auto [f, n] : count) {
    if (n > best_n) {
      best = f;
      best_n = n;
    }
  }
  if (purity) *purity = static_cast<double>(best_n) / s.texlets.size();
  return best;
}

TEST(TextureGroundTruth, MedianTexletPositionErrorAtMost3mm) {
  const auto dir = ScratchDir();
  std::vector<std::string> scenes = kScenes;
  scenes.insert(scenes.end(), kDemoScenes.begin(), kDemoScenes.end());
  for (const std::string& name : scenes) {
    const TextureCase& c = GetTextureCase(name);
    std::vector<double> err;
    for (const Texlet& t : c.result.texlets) {
      Eigen::Vector3d gt;
      if (GroundTruthPoint(c.frame.gt, c.frame.rig, t.pixel.x(), t.pixel.y(), gt)) {
        err.push_back((t.position - gt).norm());
      }
    }
    ASSERT_GT(err.size(), 1000u) << name;
    const double median = Median(err);
    std::cout << name << ": " << c.result.texlets.size() << " texlets, median error "
              << median * 1000 << " mm, surflings " << c.result.surflings.size() << ", surfaces "
              << c.result.surfaces.size() << "\n";
    EXPECT_LE(median, 0.003) << name;
    SaveLayers(c, name.substr(name.find('/') + 1), dir);
  }
}

TEST(TextureGroundTruth, MedianSurflingNormalErrorAtMost8DegOnPlanarFaces) {
  for (const char* name : {"standing_box", "lying_box", "touching"}) {
    const TextureCase& c = GetTextureCase(name);
    std::vector<double> err;
    for (const Surfling& s : c.result.surflings) {
      double purity = 0;
      const int face = SurflingFace(c, s, &purity);
      if (face == 0 || purity < 1.0 || c.faces.face_pixels[face] < 500) continue;
      err.push_back(AngleBetween(s.normal, c.faces.face_normal[face]) * kRadToDeg);
    }
    ASSERT_GT(err.size(), 50u) << name;
    std::cout << name << ": median surfling normal error " << Median(err) << " deg over "
              << err.size() << "\n";
    EXPECT_LE(Median(err), 8.0) << name;
  }
}

// World up in the left camera frame.
Eigen::Vector3d UpInCam(const TextureCase& c) {
  return c.frame.rig.world_from_cam->linear().transpose() * Eigen::Vector3d::UnitZ();
}

// Surface of each texlet (invalid when it is in no surfling).
std::vector<SurfaceId> TexletSurfaces(const TextureBranchResult& r) {
  std::vector<SurfaceId> out(r.texlets.size());
  for (const Texlet& t : r.texlets) {
    if (t.surfling.valid()) out[t.id.value] = r.surflings[t.surfling.value].surface;
  }
  return out;
}

// Every box face large enough to hold 10 texlets, and not seen at a grazing angle, has one
// surface holding at least 70% of all the face's texlets (coverage), made of at least 90%
// texlets of that face (purity). A camera above the table sees at least two such faces of
// every box (its top and a side).
TEST(TextureGroundTruth, EveryBoxFaceCoveredByOnePureSurface) {
  for (const std::string& name : kFaceScenes) {
    const TextureCase& c = GetTextureCase(name);
    const auto surface_of = TexletSurfaces(c.result);
    int faces_checked = 0, boxes = 0;
    for (const SceneObject& o : c.scene.objects) boxes += o.shape.kind == Shape::Kind::kBox;
    for (size_t f = 1; f < c.faces.face_id.size(); ++f) {
      if (c.faces.face_id[f] < 2) continue;  // objects only
      if (c.scene.objects[c.faces.face_id[f] - 2].shape.kind != Shape::Kind::kBox) continue;
      // Large enough to hold 10 texlets: 10 grid cells lie wholly inside the face.
      int cells_inside = 0;
      const HexGrid& grid = c.result.grid;
      for (int row = 0; row < grid.rows; ++row) {
        for (int col = 0; col < grid.cols; ++col) {
          bool inside = true;
          for (const Eigen::Vector2d& p : grid.Polygon(row, col)) {
            const int u = static_cast<int>(std::lround(p.x())),
                      v = static_cast<int>(std::lround(p.y()));
            inside = inside && u >= 0 && v >= 0 && u < c.faces.labels.cols &&
                     v < c.faces.labels.rows && c.faces.labels.at<int>(v, u) == static_cast<int>(f);
          }
          cells_inside += inside;
        }
      }
      if (cells_inside < 10) continue;
      // Faces seen at grazing angles (more than 70 deg between the face normal and the line
      // of sight) give texlets too thin for a normal; the branch leaves them out of surfaces
      // (a known limit, see the report), so they are not counted here.
      Eigen::Vector3d sight = Eigen::Vector3d::Zero();
      for (int v = 0; v < c.faces.labels.rows; v += 2) {
        for (int u = 0; u < c.faces.labels.cols; u += 2) {
          if (c.faces.labels.at<int>(v, u) == static_cast<int>(f)) {
            sight += c.frame.rig.camera.RayZ1(u, v).normalized();
          }
        }
      }
      if (std::abs(sight.normalized().dot(c.faces.face_normal[f])) < std::cos(70 * M_PI / 180)) {
        std::cout << name << " face " << f << ": seen at a grazing angle, skipped\n";
        continue;
      }
      std::map<int, int> by_surface;
      int on_face = 0;
      for (size_t i = 0; i < c.result.texlets.size(); ++i) {
        if (c.texlet_face[i] != static_cast<int>(f)) continue;
        ++on_face;
        if (surface_of[i].valid()) ++by_surface[surface_of[i].value];
      }
      ++faces_checked;
      int best = -1, best_n = 0;
      for (auto [sid, n] : by_surface) {
        if (n > best_n) {
          best = sid;
          best_n = n;
        }
      }
      ASSERT_GE(best, 0) << name << " face " << f << " has no surface";
      int from_face = 0;
      for (size_t i = 0; i < c.result.texlets.size(); ++i) {
        if (surface_of[i].value == best) from_face += c.texlet_face[i] == static_cast<int>(f);
      }
      const double purity = static_cast<double>(from_face) / c.result.surfaces[best].texlet_count;
      // Over all the face's texlets: those in no surface (or in small ones) count against it.
      const double coverage = static_cast<double>(best_n) / on_face;
      std::cout << name << " face " << f << ": " << on_face << " texlets, surface " << best
                << " coverage " << coverage << " purity " << purity << "\n";
      EXPECT_GE(purity, 0.9) << name << " face " << f;
      EXPECT_GE(coverage, 0.7) << name << " face " << f;
    }
    std::cout << name << ": " << faces_checked << " faces checked on " << boxes << " boxes\n";
    EXPECT_GE(faces_checked, 2 * boxes) << name;
  }
}

TEST(TextureGroundTruth, StandingBoxTopNotMergedWithSides) {
  const TextureCase& c = GetTextureCase("standing_box");
  const Eigen::Vector3d up = UpInCam(c);
  const auto surface_of = TexletSurfaces(c.result);
  std::map<int, std::pair<int, int>> top_side;  // surface -> (top texlets, side texlets)
  for (size_t i = 0; i < c.result.texlets.size(); ++i) {
    const int f = c.texlet_face[i];
    if (f == 0 || c.faces.face_id[f] != 2 || !surface_of[i].valid()) continue;
    const bool top = c.faces.face_normal[f].dot(up) > 0.9;
    auto& ts = top_side[surface_of[i].value];
    (top ? ts.first : ts.second) += 1;
  }
  int top_total = 0;
  for (auto [sid, ts] : top_side) {
    top_total += ts.first;
    EXPECT_FALSE(ts.first >= 5 && ts.second >= 5) << "surface " << sid << " holds " << ts.first
                                                  << " top and " << ts.second << " side texlets";
  }
  EXPECT_GE(top_total, 30);
}

TEST(TextureGroundTruth, CanSideIsOneSurface) {
  const TextureCase& c = GetTextureCase("can");
  const Eigen::Vector3d up = UpInCam(c);
  const auto surface_of = TexletSurfaces(c.result);
  std::map<int, int> by_surface;
  int side = 0;
  std::vector<char> is_side(c.result.texlets.size(), 0);
  for (size_t i = 0; i < c.result.texlets.size(); ++i) {
    if (c.texlet_gt_id[i] != 2) continue;
    const Texlet& t = c.result.texlets[i];
    const cv::Vec3f n = c.frame.gt.normals.at<cv::Vec3f>(
        static_cast<int>(std::lround(t.pixel.y())), static_cast<int>(std::lround(t.pixel.x())));
    if (std::abs(Eigen::Vector3d(n[0], n[1], n[2]).dot(up)) > 0.3) continue;
    is_side[i] = 1;
    if (!surface_of[i].valid()) continue;
    ++side;
    ++by_surface[surface_of[i].value];
  }
  ASSERT_GE(side, 50);
  int best = -1, best_n = 0;
  for (auto [sid, n] : by_surface) {
    if (n > best_n) {
      best = sid;
      best_n = n;
    }
  }
  int in_best = 0, side_in_best = 0;
  for (size_t i = 0; i < c.result.texlets.size(); ++i) {
    if (surface_of[i].value != best) continue;
    ++in_best;
    side_in_best += is_side[i];
  }
  std::cout << "can side: " << side << " texlets, " << best_n << " in surface " << best << " ("
            << in_best << " texlets)\n";
  EXPECT_GE(static_cast<double>(best_n) / side, 0.8);
  EXPECT_GE(static_cast<double>(side_in_best) / in_best, 0.9);
}

// No surface joins two objects: none holds 5 or more texlets of each of two objects, and none
// with 20 or more texlets holds more than 10% from a second object (ground-truth ids).
void ExpectObjectsNotMerged(const std::string& name) {
  const TextureCase& c = GetTextureCase(name);
  const auto surface_of = TexletSurfaces(c.result);
  std::map<int, std::map<int, int>> ids_of;  // surface -> GT id -> texlets
  for (size_t i = 0; i < c.result.texlets.size(); ++i) {
    if (surface_of[i].valid()) ++ids_of[surface_of[i].value][c.texlet_gt_id[i]];
  }
  int object_surfaces = 0;
  double worst = 0;
  for (auto& [sid, ids] : ids_of) {
    object_surfaces += (ids[2] >= 10 || ids[3] >= 10);
    EXPECT_FALSE(ids[2] >= 5 && ids[3] >= 5)
        << name << ": surface " << sid << " joins " << ids[2] << " texlets of one object and "
        << ids[3] << " of the other";
    const int total = c.result.surfaces[sid].texlet_count;
    if (total < 20) continue;
    const double second = static_cast<double>(std::min(ids[2], ids[3])) / total;
    worst = std::max(worst, second);
    EXPECT_LE(second, 0.1) << name << ": surface " << sid << " (" << total << " texlets) holds "
                           << ids[2] << " texlets of object 0 and " << ids[3] << " of object 1";
  }
  std::cout << name << ": " << object_surfaces << " object surfaces; largest share of a second "
            << "object in a surface of >= 20 texlets: " << worst * 100 << "%\n";
  EXPECT_GE(object_surfaces, 4) << name;
}

// "touching": a tall and a short box side by side, touching; demo/double_touching: the saltbox
// and the tea box side by side, touching, their fronts parallel and 2.5 mm apart.
TEST(TextureGroundTruth, TouchingObjectsOfDifferentHeightsNotMerged) {
  for (const char* name : {"touching", "demo/double_touching"}) ExpectObjectsNotMerged(name);
}

TEST(TextureGroundTruth, ObjectsApartNotMerged) { ExpectObjectsNotMerged("demo/double_apart"); }

// The table is found as a surface flagged is_table, and no object surface is flagged is_table
// or on_table: every surface of 20 or more texlets whose texlets are mostly table (GT id 1) is
// is_table, every one that is mostly an object is neither.
TEST(TextureGroundTruth, TableSurfaceIsTableAndObjectSurfacesAreNot) {
  std::vector<std::string> scenes = kScenes;
  scenes.insert(scenes.end(), kDemoScenes.begin(), kDemoScenes.end());
  for (const std::string& name : scenes) {
    const TextureCase& c = GetTextureCase(name);
    const auto surface_of = TexletSurfaces(c.result);
    std::map<int, std::map<int, int>> ids_of;  // surface -> GT id -> texlets
    for (size_t i = 0; i < c.result.texlets.size(); ++i) {
      if (surface_of[i].valid()) ++ids_of[surface_of[i].value][c.texlet_gt_id[i]];
    }
    int table_surfaces = 0, object_surfaces = 0;
    for (auto& [sid, ids] : ids_of) {
      const Surface& f = c.result.surfaces[sid];
      if (f.texlet_count < 20) continue;
      int majority = 0, n = 0;
      for (auto [id, count] : ids) {
        if (count > n) {
          majority = id;
          n = count;
        }
      }
      if (majority == 1) {
        ++table_surfaces;
        EXPECT_TRUE(f.is_table) << name << ": " << f;
      } else if (majority >= 2) {
        ++object_surfaces;
        EXPECT_FALSE(f.is_table) << name << ": " << f;
        EXPECT_FALSE(f.on_table) << name << ": " << f;
      }
    }
    std::cout << name << ": " << table_surfaces << " table surfaces, " << object_surfaces
              << " object surfaces of >= 20 texlets\n";
    EXPECT_GE(table_surfaces, 1) << name;
    EXPECT_GE(object_surfaces, 1) << name;
  }
}

// Issue 11 item 2: a box face turned away from the light (lit by ambient light only, with the
// sensor's noise) still gets texlets where the pair has texture: texlets of at most two
// surfaces cover at least 60% of its visible pixels (GT ids and normals; a pixel is covered
// when the hex cell it falls in holds a texlet of one of the face's two largest surfaces).
TEST(TextureGroundTruth, ShadowedFaceOfTheStandingSaltboxIsCoveredByAtMostTwoSurfaces) {
  const TextureCase& c = GetTextureCase("demo/single_standing");
  ASSERT_FALSE(c.scene.lights.empty());
  ASSERT_TRUE(c.frame.rig.world_from_cam.has_value());
  const Eigen::Vector3d light =
      c.frame.rig.world_from_cam->inverse() * c.scene.lights.front().position;
  const auto surface_of = TexletSurfaces(c.result);
  const HexGrid& grid = c.result.grid;
  std::map<std::pair<int, int>, size_t> texlet_of_cell;
  for (const Texlet& t : c.result.texlets) texlet_of_cell[{t.grid_row, t.grid_col}] = t.id.value;
  int shadowed = 0;
  for (size_t f = 1; f < c.faces.face_id.size(); ++f) {
    if (c.faces.face_id[f] < 2 || c.faces.face_pixels[f] < 2000) continue;
    // The face's centre from its GT points; turned away when the light is behind its plane.
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    int n = 0;
    for (int v = 0; v < c.faces.labels.rows; ++v) {
      for (int u = 0; u < c.faces.labels.cols; ++u) {
        Eigen::Vector3d p;
        if (c.faces.labels.at<int>(v, u) == static_cast<int>(f) &&
            GroundTruthPoint(c.frame.gt, c.frame.rig, u, v, p)) {
          centre += p;
          ++n;
        }
      }
    }
    centre /= std::max(n, 1);
    if (c.faces.face_normal[f].dot(light - centre) >= 0) continue;
    ++shadowed;
    std::map<int, int> by_surface;
    for (size_t i = 0; i < c.result.texlets.size(); ++i) {
      if (c.texlet_face[i] == static_cast<int>(f) && surface_of[i].valid())
        ++by_surface[surface_of[i].value];
    }
    std::vector<std::pair<int, int>> ranked;  // (texlets, surface)
    for (auto [sid, k] : by_surface) ranked.push_back({k, sid});
    std::sort(ranked.rbegin(), ranked.rend());
    std::set<int> top;
    for (size_t k = 0; k < ranked.size() && k < 2; ++k) top.insert(ranked[k].second);
    int covered = 0, any_texlet = 0;
    for (int v = 0; v < c.faces.labels.rows; ++v) {
      for (int u = 0; u < c.faces.labels.cols; ++u) {
        if (c.faces.labels.at<int>(v, u) != static_cast<int>(f)) continue;
        int row = 0, col = 0;
        grid.CellOf(u, v, row, col);
        const auto it = texlet_of_cell.find({row, col});
        if (it == texlet_of_cell.end()) continue;
        ++any_texlet;
        covered += surface_of[it->second].valid() && top.count(surface_of[it->second].value);
      }
    }
    const double px = c.faces.face_pixels[f];
    std::cout << "shadowed face " << f << ": " << c.faces.face_pixels[f] << " px, texlets cover "
              << 100.0 * any_texlet / px << "%, the two largest of " << ranked.size()
              << " surfaces " << 100.0 * covered / px << "%\n";
    EXPECT_GE(covered / px, 0.6) << "face " << f;
  }
  EXPECT_GE(shadowed, 1) << "the light sits behind no visible box face";
}

TEST(TextureGroundTruth, RansacTablePlaneWithin5mmAnd2Deg) {
  for (const std::string& name : kScenes) {
    const TextureCase& c = GetTextureCase(name);
    TableOptions options;
    options.use_calibration = false;
    const TablePlane table = FindTablePlane(c.result.texlets, c.frame.rig, options);
    ASSERT_EQ(table.source, TablePlane::Source::kRansac) << name;
    const Eigen::Vector4d gt = *c.frame.rig.table_plane_in_cam;
    const double angle = AngleBetween(table.plane_in_cam.head<3>(), gt.head<3>()) * kRadToDeg;
    // Where the optical axis meets the true table: its distance to the estimated plane.
    const Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d on_table = -gt.w() / gt.head<3>().dot(axis) * axis;
    const double offset = std::abs(SignedDistance(table.plane_in_cam, on_table));
    std::cout << name << ": RANSAC table " << angle << " deg, " << offset * 1000 << " mm\n";
    EXPECT_LE(angle, 2.0) << name;
    EXPECT_LE(offset, 0.005) << name;
  }
}

TEST(TextureGroundTruth, BoundarySurflingsNearTrueFaceBoundaryPointingOutwards) {
  double dot_sum = 0;
  int checked = 0, near = 0;
  for (const char* name : {"standing_box", "lying_box", "touching"}) {
    const TextureCase& c = GetTextureCase(name);
    const cv::Mat& labels = c.faces.labels;
    std::map<int, std::vector<Eigen::Vector3d>> edge_points;  // face -> GT boundary points
    for (int r = 1; r + 1 < labels.rows; ++r) {
      for (int col = 1; col + 1 < labels.cols; ++col) {
        const int f = labels.at<int>(r, col);
        if (f == 0 || c.faces.face_id[f] < 2) continue;
        if (labels.at<int>(r - 1, col) == f && labels.at<int>(r + 1, col) == f &&
            labels.at<int>(r, col - 1) == f && labels.at<int>(r, col + 1) == f) {
          continue;
        }
        Eigen::Vector3d p;
        if (GroundTruthPoint(c.frame.gt, c.frame.rig, col, r, p)) edge_points[f].push_back(p);
      }
    }
    for (const Surfling& s : c.result.surflings) {
      if (!s.boundary || s.on_table) continue;
      double purity = 0;
      const int f = SurflingFace(c, s, &purity);
      if (f == 0 || purity < 0.8 || c.faces.face_id[f] < 2 || edge_points[f].empty()) continue;
      double best = 1e9;
      Eigen::Vector3d q = Eigen::Vector3d::Zero();
      for (const Eigen::Vector3d& p : edge_points[f]) {
        const double d = (p - s.boundary_point).norm();
        if (d < best) {
          best = d;
          q = p;
        }
      }
      const Eigen::Vector3d n = c.faces.face_normal[f];
      Eigen::Vector3d outward = q - s.centre;
      outward -= outward.dot(n) * n;
      if (outward.norm() < 1e-6) continue;
      ++checked;
      near += best <= 0.01;
      if (best > 0.01)
        std::cout << name << " far " << best * 1000 << " mm: " << s << " face " << f << "\n";
      dot_sum += outward.normalized().dot(s.boundary_direction);
    }
  }
  ASSERT_GE(checked, 20);
  std::cout << "boundary surflings: " << checked << ", within 1 cm: " << near
            << ", mean outward dot " << dot_sum / checked << "\n";
  EXPECT_GE(static_cast<double>(near) / checked, 0.9);
  EXPECT_GT(dot_sum / checked, 0.7);
}

}  // namespace
}  // namespace ecvgrasp::testing
