// SPDX-License-Identifier: MIT
// The 3D report layers: every layer of both branches and grasp contacts render without GL
// errors from the camera view and a ring view, draw where their features project, and keep
// their colours (a contour in its DistinctColour, a surface's surflings in the surface's).
#include "render/osmesa/layers_3d.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "core/geometry/pose.h"
#include "core/io/image_io.h"
#include "render/osmesa/inspection_renderer.h"
#include "render/overlay/draw_util.h"
#include "tests/render/render_test_scenes.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {

// A small hierarchy in the left camera frame of `rig`: a box top's outline as segments and two
// contours (a pair), texlets and surflings on the top face and on the table.
struct Hierarchy {
  EdgeBranchResult edges;
  TextureBranchResult texture;
};

Hierarchy MakeHierarchy(const StereoRig& rig) {
  const Eigen::Isometry3d cam_from_world = rig.world_from_cam->inverse();
  Hierarchy h;
  // Two parallel edges of a 10 cm x 6 cm top face at z = 0.1 m.
  for (int side = 0; side < 2; ++side) {
    Contour c;
    c.id = ContourId{side};
    const double y = side == 0 ? -0.03 : 0.03;
    for (int i = 0; i <= 10; ++i) {
      LineSegment3D s;
      s.position = cam_from_world * Eigen::Vector3d(-0.05 + 0.01 * i, y, 0.1);
      s.direction = cam_from_world.linear() * Eigen::Vector3d::UnitX();
      s.length = 0.008;
      c.segments.push_back(static_cast<int>(h.edges.segments.size()));
      c.points.push_back(s.position);
      h.edges.segments.push_back(s);
    }
    c.polyline = {c.points.front(), c.points.back()};
    c.centre = 0.5 * (c.points.front() + c.points.back());
    h.edges.contours.push_back(c);
  }
  ContourPair pair;
  pair.a = ContourId{0};
  pair.b = ContourId{1};
  h.edges.contour_pairs.push_back(pair);
  // Texlets on the top face (surfling 0, surface 0) and on the table (surfling 1, surface 1).
  h.texture.grid.radius = 6;
  const Eigen::Vector3d up_in_cam = cam_from_world.linear() * Eigen::Vector3d::UnitZ();
  for (int s = 0; s < 2; ++s) {
    Surfling f;
    f.id = SurflingId(s);
    const double z = s == 0 ? 0.1 : 0.0;
    const Eigen::Vector3d centre(s == 0 ? 0.0 : 0.15, 0.0, z);
    f.centre = cam_from_world * centre;
    f.normal = up_in_cam;
    f.major_axis = cam_from_world.linear() * Eigen::Vector3d::UnitX();
    f.length = 0.08;
    f.width = 0.04;
    f.colour = s == 0 ? Eigen::Vector3f(0.6f, 0.1f, 0.1f) : Eigen::Vector3f(0.3f, 0.2f, 0.1f);
    f.surface = SurfaceId(s);
    f.boundary = true;
    f.boundary_direction = cam_from_world.linear() * Eigen::Vector3d::UnitY();
    f.corner = s == 0;
    f.on_table = s == 1;
    for (int i = 0; i < 9; ++i) {
      Texlet t;
      t.id = TexletId(static_cast<int>(h.texture.texlets.size()));
      t.position =
          cam_from_world * (centre + Eigen::Vector3d(0.02 * (i % 3 - 1), 0.01 * (i / 3 - 1), 0));
      t.normal = up_in_cam;
      t.colour = f.colour;
      t.surfling = f.id;
      t.on_table = s == 1;
      f.texlets.push_back(t.id);
      h.texture.texlets.push_back(t);
    }
    h.texture.surflings.push_back(f);
    Surface surface;
    surface.id = SurfaceId(s);
    surface.surflings = {f.id};
    surface.is_table = s == 1;
    h.texture.surfaces.push_back(surface);
  }
  return h;
}

// The colour at pixel p as linear RGB.
Eigen::Vector3f PixelRgb(const cv::Mat& bgr, const Eigen::Vector2d& p) {
  const cv::Vec3b v =
      bgr.at<cv::Vec3b>(static_cast<int>(std::lround(p.y())), static_cast<int>(std::lround(p.x())));
  const Rgba c = RgbaFromBgr(v[0], v[1], v[2]);
  return c.head<3>();
}

// Hue-like comparison: the pixel's chromaticity against the colour's (shading scales both).
double ChromaDistance(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  return ((a / std::max(a.sum(), 1e-6f)) - (b / std::max(b.sum(), 1e-6f))).norm();
}

TEST(Layers3DTest, EveryLayerRendersFromEveryViewWithoutGlErrors) {
  const StereoRig rig = testing::MakeRig(640, 480, {0.0, -0.45, 0.45}, {0, 0, 0.05});
  const Hierarchy h = MakeHierarchy(rig);
  std::vector<Layer3D> layers = EdgeLayers3D(h.edges, *rig.world_from_cam);
  for (Layer3D& l : TextureLayers3D(h.texture, *rig.world_from_cam, rig.camera.fx)) {
    layers.push_back(std::move(l));
  }
  ASSERT_EQ(layers.size(), 6u);
  InspectionViewOptions vo;
  vo.width = 320;
  vo.ring_views = 4;
  const Eigen::AlignedBox3d focus(Eigen::Vector3d(-0.1, -0.05, 0), Eigen::Vector3d(0.2, 0.05, 0.1));
  const std::vector<InspectionView> views = MakeInspectionViews(rig, focus, vo);
  InspectionRenderer renderer;
  const cv::Mat empty = renderer.Render(DrawList{}, views[0]);
  const auto dir = testing::ScratchDir();
  for (const Layer3D& layer : layers) {
    EXPECT_FALSE(layer.draw.empty()) << layer.id;
    EXPECT_FALSE(layer.counts.empty()) << layer.id;
    for (const InspectionView& view : views) {
      cv::Mat image;
      ASSERT_NO_THROW(image = renderer.Render(layer.draw, view)) << layer.id << " " << view.id;
      cv::Mat diff;
      cv::absdiff(image, empty, diff);
      cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
      EXPECT_GT(cv::countNonZero(diff > 8), 50) << layer.id << " drew nothing in " << view.id;
      if (view.id == "camera" || view.id == "ring-1") {
        WritePng(dir / (layer.id + "-" + view.id + ".png"), image);
      }
    }
  }
  // Colours where features project in the camera view.
  const InspectionView& cam = views[0];
  const Eigen::Isometry3d cam_from_world = cam.world_from_cam.inverse();
  auto project = [&](const Eigen::Vector3d& p_in_world) {
    return cam.camera.Project(cam_from_world * p_in_world);
  };
  auto distinct = [](int i) {
    const cv::Scalar c = DistinctColour(i);
    return RgbaFromBgr(c[0], c[1], c[2]).head<3>().eval();
  };
  const cv::Mat contours = renderer.Render(layers[1].draw, cam);
  for (int side = 0; side < 2; ++side) {
    const Eigen::Vector3d mid(0.0, side == 0 ? -0.03 : 0.03, 0.1);
    EXPECT_LT(ChromaDistance(PixelRgb(contours, project(mid)), distinct(side)), 0.05) << side;
  }
  const cv::Mat surfaces = renderer.Render(layers[5].draw, cam);
  // Surface 0's surfling (off its boundary arrow) in DistinctColour(0); the table's grey.
  EXPECT_LT(ChromaDistance(PixelRgb(surfaces, project({-0.03, -0.015, 0.1})), distinct(0)), 0.05);
  const Eigen::Vector3f table = PixelRgb(surfaces, project({0.12, -0.015, 0.0}));
  EXPECT_LT(ChromaDistance(table, Eigen::Vector3f(1, 1, 1)), 0.03);
  const cv::Mat texlets = renderer.Render(layers[3].draw, cam);
  EXPECT_LT(ChromaDistance(PixelRgb(texlets, project({0.0, 0.0, 0.1})),
                           Eigen::Vector3f(0.6f, 0.1f, 0.1f)),
            0.05);
}

TEST(Layers3DTest, SceneGeometryAndContactsRender) {
  const Scene scene = testing::MakeDemoLikeScene(640, 480);
  DrawList draw;
  AddSceneGeometry(scene, draw);
  const size_t scene_triangles = draw.triangle_count();
  EXPECT_GT(scene_triangles, 10u);
  // Two contacts on the first object's bounding box, pushing inwards along world x.
  Eigen::AlignedBox3d first;
  for (const Eigen::Vector3f& v : scene.objects[0].parts[0].mesh.vertices) {
    first.extend(scene.objects[0].world_from_object * v.cast<double>());
  }
  const Eigen::Vector3d c = first.center();
  const double half = 0.5 * first.sizes().x();
  AddContact(draw, c + Eigen::Vector3d(half, 0, 0), {-1, 0, 0}, 0.5, Rgba(0.1f, 0.8f, 0.2f, 1));
  AddContact(draw, c - Eigen::Vector3d(half, 0, 0), {1, 0, 0}, 0.5, Rgba(0.1f, 0.8f, 0.2f, 1));
  EXPECT_GT(draw.triangle_count(), scene_triangles);
  InspectionViewOptions vo;
  vo.width = 480;
  vo.ring_views = 3;
  InspectionRenderer renderer;
  const Eigen::AlignedBox3d focus = SceneObjectBounds(scene);
  EXPECT_GT(focus.sizes().minCoeff(), 0.03);
  EXPECT_LT(focus.sizes().maxCoeff(), 0.6);
  const auto dir = testing::ScratchDir();
  for (const InspectionView& view : MakeInspectionViews(scene.rig, focus, vo)) {
    cv::Mat image;
    ASSERT_NO_THROW(image = renderer.Render(draw, view)) << view.id;
    WritePng(dir / ("scene-" + view.id + ".png"), image);
  }
}

}  // namespace
}  // namespace ecvgrasp
