// SPDX-License-Identifier: MIT
// The OSMesa inspection renderer against the Embree renderer's ground truth: silhouettes of
// known meshes from known poses (projected bounding box within 1 px, pixel coverage within 1%),
// the projection against PinholeCamera::Project, every drawing primitive without GL errors,
// GL errors as exceptions with context, determinism, the ring of views, and no DISPLAY needed.
#include "render/osmesa/inspection_renderer.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "core/common/errors.h"
#include "core/common/units.h"
#include "core/geometry/pose.h"
#include "core/io/image_io.h"
#include "render/embree/stereo_renderer.h"
#include "render/osmesa/gl_context.h"
#include "tests/render/render_test_scenes.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {

using testing::AddObject;
using testing::MakeBox;
using testing::MakeCylinder;
using testing::MakeRig;
using testing::MakeTableScene;

// Unlit flat colours, one per ground-truth id, on a black background.
const Rgba kTableColour(1, 0, 0, 1);
const Rgba kObjectColour(0, 1, 0, 1);

InspectionRenderOptions Exact() {
  InspectionRenderOptions o;
  o.samples = 1;
  o.feature_offset_mm = 0;
  o.background = Eigen::Vector3f::Zero();
  return o;
}

// The scene's meshes as flat id colours: table red, the object green.
DrawList IdDrawList(const Scene& scene) {
  DrawList draw;
  const TriangleStyle flat{/*lit=*/false, /*context=*/true};
  draw.AddMesh(scene.table.part.mesh, Eigen::Isometry3d::Identity(), kTableColour, flat, false);
  for (const SceneObject& o : scene.objects) {
    for (const MeshPart& part : o.parts) {
      draw.AddMesh(part.mesh, o.world_from_object, kObjectColour, flat, false);
    }
  }
  return draw;
}

InspectionView CameraView(const Scene& scene) {
  return {"camera", "camera", scene.rig.camera, *scene.rig.world_from_cam};
}

struct Silhouette {
  long pixels = 0;
  cv::Rect box;  // inclusive pixel bounds as a Rect
};

Silhouette FromMask(const cv::Mat& mask) {
  Silhouette s;
  s.pixels = cv::countNonZero(mask);
  if (s.pixels > 0) s.box = cv::boundingRect(mask);
  return s;
}

// Renders the scene with Embree (ids) and OSMesa (flat colours) and compares the object's
// silhouette: bounding box within 1 px, pixel coverage within 1%.
void ExpectSilhouetteMatches(const Scene& scene, const std::string& tag) {
  RenderOptions embree;
  embree.samples_per_pixel = 1;
  embree.noise = false;
  embree.shadows = false;
  const StereoFrame frame = RenderStereo(scene, embree);
  InspectionRenderer renderer(Exact());
  const cv::Mat image = renderer.Render(IdDrawList(scene), CameraView(scene));
  ASSERT_EQ(image.size(), frame.gt.ids.size());

  std::vector<cv::Mat> bgr;
  cv::split(image, bgr);
  const cv::Mat gl_object = bgr[1] > 127, gl_table = bgr[2] > 127;
  const cv::Mat gt_object = frame.gt.ids == GroundTruthObjectId(0);
  const cv::Mat gt_table = frame.gt.ids == kGroundTruthTable;
  const Silhouette a = FromMask(gl_object), b = FromMask(gt_object);
  const bool ok_box =
      b.pixels > 0 && std::abs(a.box.x - b.box.x) <= 1 && std::abs(a.box.y - b.box.y) <= 1 &&
      std::abs(a.box.br().x - b.box.br().x) <= 1 && std::abs(a.box.br().y - b.box.br().y) <= 1;
  const double coverage = std::abs(static_cast<double>(a.pixels - b.pixels)) / b.pixels;
  cv::Mat differ;
  cv::bitwise_xor(gl_object, gt_object, differ);
  if (!ok_box || coverage > 0.01) {
    const auto dir = testing::ScratchDir();
    WritePng(dir / (tag + "-osmesa.png"), image);
    WritePng(dir / (tag + "-embree-object.png"), gt_object);
    WritePng(dir / (tag + "-differ.png"), differ);
  }
  EXPECT_GT(b.pixels, 500) << tag << ": the object should fill a good part of the view";
  EXPECT_TRUE(ok_box) << tag << ": OSMesa box " << a.box << " vs Embree " << b.box;
  EXPECT_LE(coverage, 0.01) << tag << ": OSMesa " << a.pixels << " px vs Embree " << b.pixels;
  // The table is seen around the object the same way (an independent, larger silhouette).
  const long table_gl = cv::countNonZero(gl_table), table_gt = cv::countNonZero(gt_table);
  EXPECT_LE(std::abs(static_cast<double>(table_gl - table_gt)) / table_gt, 0.01) << tag;
  // And the pixels that disagree are a thin boundary, not a shifted image.
  EXPECT_LE(cv::countNonZero(differ), 0.03 * b.pixels) << tag;
}

Scene BoxScene(const Eigen::Vector3d& eye, double yaw_deg) {
  Material m;
  Scene scene = MakeTableScene(MakeRig(320, 240, eye, {0, 0, 0.05}), m);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = RotationFromRpy(0, 0, yaw_deg * kDegToRad);
  pose.translation() = Eigen::Vector3d(0.01, 0.02, 0.06);
  AddObject(scene, "box", MakeBox({0.16, 0.07, 0.12}), m, pose);
  return scene;
}

TEST(InspectionRendererTest, BoxSilhouetteMatchesEmbreeIds) {
  ExpectSilhouetteMatches(BoxScene({0.0, -0.6, 0.5}, 30), "box-front");
  ExpectSilhouetteMatches(BoxScene({0.45, 0.3, 0.35}, -20), "box-side");
}

TEST(InspectionRendererTest, TiltedCylinderSilhouetteMatchesEmbreeIds) {
  Material m;
  Scene scene = MakeTableScene(MakeRig(320, 240, {-0.3, -0.5, 0.45}, {0, 0, 0.05}), m);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = RotationFromRpy(1.2, 0.3, 0.4);  // lying, rotated
  pose.translation() = Eigen::Vector3d(0.0, 0.0, 0.04);
  AddObject(scene, "can", MakeCylinder(0.035, 0.12, 48), m, pose);
  ExpectSilhouetteMatches(scene, "cylinder");
}

TEST(InspectionRendererTest, ClipFromCamProjectsLikeThePinholeCamera) {
  PinholeCamera camera;
  camera.width = 640;
  camera.height = 480;
  camera.fx = 600;
  camera.fy = 590;
  camera.cx = 322.3;
  camera.cy = 236.8;
  const Eigen::Matrix4f clip_from_cam = ClipFromCam(camera, 0.1, 5.0);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> xy(-0.4, 0.4), z(0.2, 4.0);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p(xy(rng), xy(rng), z(rng));
    const Eigen::Vector4f clip = clip_from_cam * Eigen::Vector4f(p.x(), p.y(), p.z(), 1);
    const double ndc_x = clip.x() / clip.w(), ndc_y = clip.y() / clip.w();
    // Window coordinates to OpenCV pixel coordinates: u = x_win - 0.5 (row 0 on top).
    const double u = (ndc_x + 1) * 0.5 * camera.width - 0.5;
    const double v = (ndc_y + 1) * 0.5 * camera.height - 0.5;
    const Eigen::Vector2d expected = camera.Project(p);
    EXPECT_NEAR(u, expected.x(), 2e-3);
    EXPECT_NEAR(v, expected.y(), 2e-3);
    const double ndc_z = clip.z() / clip.w();
    EXPECT_GT(ndc_z, -1);
    EXPECT_LT(ndc_z, 1);
  }
}

TEST(InspectionRendererTest, ASinglePixelPointLandsOnItsProjectedPixel) {
  // A tiny disc facing the camera at a known point covers exactly the pixel Project() gives.
  InspectionRenderer renderer(Exact());
  InspectionView view;
  view.camera.width = 64;
  view.camera.height = 48;
  view.camera.fx = view.camera.fy = 50;
  view.camera.cx = 31.5;
  view.camera.cy = 23.5;
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0.1, 0.05, 1.0), Eigen::Vector3d(-0.3, 0.2, 1)}) {
    DrawList draw;
    // Radius 0.4 px at 1 m: covers only the centre of the pixel it is centred on.
    const Eigen::Vector2d uv = view.camera.Project(p);
    const Eigen::Vector3d centre(std::round(uv.x()), std::round(uv.y()), 1.0);
    const Eigen::Vector3d q = view.camera.RayZ1(centre.x(), centre.y());
    draw.AddDisc(q, -Eigen::Vector3d::UnitZ(), 0.4 / 50, kObjectColour, 12, {false, false});
    const cv::Mat image = renderer.Render(draw, view);
    std::vector<cv::Point> lit;
    cv::Mat green;
    cv::extractChannel(image, green, 1);
    cv::findNonZero(green > 127, lit);
    ASSERT_EQ(lit.size(), 1u);
    EXPECT_EQ(lit[0].x, static_cast<int>(centre.x()));
    EXPECT_EQ(lit[0].y, static_cast<int>(centre.y()));
  }
}

// Pixels that differ from the background.
long Drawn(const cv::Mat& image, const cv::Mat& empty) {
  cv::Mat diff;
  cv::absdiff(image, empty, diff);
  cv::Mat grey;
  cv::transform(diff, grey, cv::Matx13f(1, 1, 1));
  return cv::countNonZero(grey > 0);
}

TEST(InspectionRendererTest, EveryPrimitiveDrawsWithoutGlErrors) {
  InspectionRenderer renderer;  // default: multisampled, lit
  EXPECT_GT(renderer.samples(), 0);
  const Eigen::Vector3d eye(0.4, -0.5, 0.4), target(0, 0, 0.03);
  InspectionView view{"v", "v", MakeRig(200, 150, eye, target).camera, LookAt(eye, target)};
  DrawList nothing;
  nothing.AddLine({0, 0, -5}, {0, 0, -5.001}, Rgba(0, 0, 0, 0), 1);  // bounds only, invisible
  const cv::Mat empty = renderer.Render(nothing, view);
  const Rgba red(0.8f, 0.1f, 0.1f, 1), clear(0.2f, 0.4f, 0.9f, 0.35f);
  std::vector<std::pair<std::string, DrawList>> cases(8);
  cases[0].first = "disc";
  cases[0].second.AddDisc({0, 0, 0.02}, {0, 0, 1}, 0.02, red);
  cases[1].first = "rectangle";
  cases[1].second.AddRectangle({0, 0, 0.02}, {0.02, 0, 0}, {0, 0.01, 0}, red);
  cases[2].first = "cone";
  cases[2].second.AddCone({0, 0, 0.0}, {0, 0, 1}, 0.05, 0.4, clear);
  cases[3].first = "sphere";
  cases[3].second.AddSphere({0, 0, 0.03}, 0.015, red);
  cases[4].first = "cylinder";
  cases[4].second.AddCylinder({0, 0, 0}, {0, 0, 0.05}, 0.01, red);
  cases[5].first = "box";
  cases[5].second.AddBox(Eigen::Isometry3d::Identity(), {0.03, 0.02, 0.01}, red);
  cases[6].first = "arrow";
  cases[6].second.AddArrow({0, 0, 0}, {0.05, 0, 0.02}, red, 3);
  cases[7].first = "polyline";
  cases[7].second.AddPolyline({{-0.05, 0, 0}, {0, 0.03, 0.01}, {0.05, 0, 0}}, red, 2, true);
  for (auto& [name, draw] : cases) {
    draw.Append(nothing);
    cv::Mat image;
    ASSERT_NO_THROW(image = renderer.Render(draw, view)) << name;
    EXPECT_GT(Drawn(image, empty), 20) << name << " drew nothing";
  }
  EXPECT_NO_THROW(internal::CheckGl("after all primitives"));
}

TEST(InspectionRendererTest, WideLinesHaveTheirWidthInPixels) {
  InspectionRenderer renderer(Exact());
  InspectionView view;
  view.camera.width = 100;
  view.camera.height = 80;
  view.camera.fx = view.camera.fy = 100;
  view.camera.cx = 49.5;
  view.camera.cy = 39.5;
  for (float width : {1.0f, 3.0f, 6.0f}) {
    DrawList draw;
    // Horizontal line across the middle at 1 m.
    draw.AddLine({-0.3, 0.0, 1.0}, {0.3, 0.0, 1.0}, kObjectColour, width);
    const cv::Mat image = renderer.Render(draw, view);
    cv::Mat green;
    cv::extractChannel(image, green, 1);
    const int column_count = cv::countNonZero(green.col(50) > 127);
    EXPECT_NEAR(column_count, width, 1.0) << "width " << width;
    // Length: 0.6 m at f = 100 is 60 px, plus square caps of half the width at each end.
    const double area = (60 + width) * width;
    EXPECT_NEAR(cv::countNonZero(green > 127), area, 0.05 * area + 2) << "width " << width;
  }
}

TEST(InspectionRendererTest, LineCrossingTheNearPlaneIsClippedNotLost) {
  InspectionRenderer renderer(Exact());
  InspectionView view;
  view.camera.width = 80;
  view.camera.height = 60;
  view.camera.fx = view.camera.fy = 60;
  view.camera.cx = 39.5;
  view.camera.cy = 29.5;
  DrawList draw;
  draw.AddLine({0.05, 0.05, -1.0}, {0.05, 0.05, 2.0}, kObjectColour, 3);  // from behind the eye
  draw.AddDisc({0, 0, 3.0}, {0, 0, -1}, 0.01, kTableColour);              // sets the depth range
  const cv::Mat image = renderer.Render(draw, view);
  cv::Mat green;
  cv::extractChannel(image, green, 1);
  EXPECT_GT(cv::countNonZero(green > 127), 30);
}

TEST(InspectionRendererTest, RendersAreDeterministic) {
  const Scene scene = testing::MakeDemoLikeScene(320, 240);
  DrawList draw;
  for (const SceneObject& o : scene.objects) {
    for (const MeshPart& p : o.parts)
      draw.AddMesh(p.mesh, o.world_from_object, Opaque(p.material.albedo));
  }
  draw.AddCone({0, 0, 0.1}, {0, 0, 1}, 0.05, 0.3, Rgba(0.2f, 0.5f, 0.9f, 0.4f));
  InspectionRenderer renderer;
  const cv::Mat a = renderer.Render(draw, CameraView(scene));
  const cv::Mat b = renderer.Render(draw, CameraView(scene));
  InspectionRenderer other;
  const cv::Mat c = other.Render(draw, CameraView(scene));
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(a, c, cv::NORM_INF), 0);
}

TEST(InspectionRendererTest, GlErrorsBecomeExceptionsNamingTheStep) {
  InspectionRenderer renderer;  // makes a context current
  glEnable(0x7fff);             // not a capability: GL_INVALID_ENUM
  try {
    internal::CheckGl("enabling a bogus capability");
    FAIL() << "no exception";
  } catch (const WorkError& e) {
    EXPECT_NE(std::string(e.what()).find("enabling a bogus capability"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("GL_INVALID_ENUM"), std::string::npos);
  }
  EXPECT_NO_THROW(internal::CheckGl("after the error was reported"));
  InspectionView view;
  view.camera.width = 0;
  EXPECT_THROW(renderer.Render(DrawList{}, view), WorkError);
  EXPECT_THROW(internal::MakeProgram("broken", "#version 330 core\nvoid main() { nonsense; }", "",
                                     "#version 330 core\nvoid main() {}"),
               WorkError);
}

TEST(InspectionRendererTest, BadOptionsNameTheField) {
  InspectionRenderOptions o;
  o.samples = 0;
  try {
    InspectionRenderer renderer(o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "inspect.samples");
  }
  InspectionViewOptions v;
  v.elevation_deg = 95;
  try {
    v.Check();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "views.elevation_deg");
  }
}

TEST(InspectionRendererTest, WorksWithNoDisplay) {
  unsetenv("DISPLAY");
  unsetenv("WAYLAND_DISPLAY");
  ASSERT_EQ(std::getenv("DISPLAY"), nullptr);
  InspectionRenderer renderer;
  EXPECT_NE(renderer.gl_description().find("OpenGL"), std::string::npos);
  DrawList draw;
  draw.AddSphere({0, 0, 1}, 0.2, kObjectColour);
  InspectionView view;
  view.camera.width = 40;
  view.camera.height = 30;
  view.camera.fx = view.camera.fy = 40;
  view.camera.cx = 19.5;
  view.camera.cy = 14.5;
  const cv::Mat image = renderer.Render(draw, view);
  EXPECT_GT(image.at<cv::Vec3b>(15, 20)[1], 100);
}

TEST(InspectionViewsTest, CameraViewThenARingLookingAtTheFocus) {
  const StereoRig rig = MakeRig(1280, 960, {0.1, -0.6, 0.5}, {0, 0, 0.05});
  Eigen::AlignedBox3d focus(Eigen::Vector3d(-0.1, -0.05, 0), Eigen::Vector3d(0.1, 0.08, 0.2));
  InspectionViewOptions options;
  options.width = 320;
  options.ring_views = 6;
  const std::vector<InspectionView> views = MakeInspectionViews(rig, focus, options);
  ASSERT_EQ(views.size(), 7u);
  EXPECT_EQ(views[0].id, "camera");
  EXPECT_EQ(views[0].camera.height, 240);
  // The scaled camera view sees a world point at the scaled pixel of the full camera.
  const Eigen::Vector3d p_world(0.03, 0.02, 0.04);
  const Eigen::Vector2d full = rig.camera.Project(rig.world_from_cam->inverse() * p_world);
  const Eigen::Vector2d small =
      views[0].camera.Project(views[0].world_from_cam.inverse() * p_world);
  EXPECT_NEAR(small.x() + 0.5, (full.x() + 0.5) * 0.25, 1e-9);
  EXPECT_NEAR(small.y() + 0.5, (full.y() + 0.5) * 0.25, 1e-9);
  const double radius = 0.5 * focus.diagonal().norm();
  for (size_t i = 1; i < views.size(); ++i) {
    const InspectionView& v = views[i];
    const Eigen::Vector3d c = v.world_from_cam.inverse() * focus.center();
    const Eigen::Vector2d uv = v.camera.Project(c);
    EXPECT_NEAR(uv.x(), 0.5 * v.camera.width - 0.5, 1e-6) << v.id;
    EXPECT_NEAR(uv.y(), 0.5 * v.camera.height - 0.5, 1e-6) << v.id;
    // The focus sphere fits: its angular radius is below the half field of view.
    const double half_fov_y = std::atan(0.5 * v.camera.height / v.camera.fy);
    EXPECT_LT(std::asin(radius / c.norm()), half_fov_y) << v.id;
    // Elevation above the table: the optical axis points down by the elevation angle.
    const Eigen::Vector3d axis = v.world_from_cam.linear().col(2);
    EXPECT_NEAR(std::asin(-axis.z()) * kRadToDeg, options.elevation_deg, 1e-6) << v.id;
    // Image "up" is world up (no roll).
    EXPECT_NEAR(v.world_from_cam.linear().col(0).z(), 0, 1e-9) << v.id;
  }
  // The first ring view is on the left camera's side of the focus.
  const Eigen::Vector3d to_cam = rig.world_from_cam->translation() - focus.center();
  const Eigen::Vector3d to_ring = views[1].world_from_cam.translation() - focus.center();
  EXPECT_GT(to_cam.head<2>().normalized().dot(to_ring.head<2>().normalized()), 0.999);
}

}  // namespace
}  // namespace ecvgrasp
