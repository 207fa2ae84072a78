// SPDX-License-Identifier: MIT
// The Embree renderer against analytic ground truth: projection and disparity of a known
// point, depth of the table plane, ids and normals of a box, the stereo shift of a textured
// fronto-parallel plane, determinism, shadows, noise statistics and option checks.
#include "render/embree/stereo_renderer.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "core/common/errors.h"
#include "core/geometry/colour.h"
#include "core/io/stereo_frame.h"
#include "tests/render/render_test_scenes.h"
#include "tests/testing/test_paths.h"

namespace ecvgrasp {
namespace {

using testing::AddObject;
using testing::MakeBox;
using testing::MakeRectangle;
using testing::MakeRig;
using testing::MakeTableScene;

// Mean of the three channels after undoing sRGB: proportional to rendered radiance.
cv::Mat LinearGrey(const cv::Mat& bgr) {
  const float* to_linear = SrgbByteToLinearTable();
  cv::Mat out(bgr.size(), CV_32F);
  for (int r = 0; r < bgr.rows; ++r) {
    for (int c = 0; c < bgr.cols; ++c) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(r, c);
      out.at<float>(r, c) = (to_linear[p[0]] + to_linear[p[1]] + to_linear[p[2]]) / 3.0f;
    }
  }
  return out;
}

Eigen::Vector2d WeightedCentroid(const cv::Mat& weights) {
  double sum = 0, su = 0, sv = 0;
  for (int r = 0; r < weights.rows; ++r) {
    for (int c = 0; c < weights.cols; ++c) {
      const double w = weights.at<float>(r, c);
      sum += w;
      su += w * c;
      sv += w * r;
    }
  }
  return {su / sum, sv / sum};
}

// Mean linear grey of the 5x5 patch around the pixel nearest to (u, v).
double PatchMean(const cv::Mat& grey, const Eigen::Vector2d& uv) {
  const int c = static_cast<int>(std::lround(uv.x())), r = static_cast<int>(std::lround(uv.y()));
  return cv::mean(grey(cv::Rect(c - 2, r - 2, 5, 5)))[0];
}

cv::Point Pixel(const Eigen::Vector2d& uv) {
  return {static_cast<int>(std::lround(uv.x())), static_cast<int>(std::lround(uv.y()))};
}

Eigen::Vector3d InCam(const Scene& scene, const Eigen::Vector3d& p_in_world) {
  return scene.rig.world_from_cam->inverse() * p_in_world;
}

Eigen::Vector3d NormalAt(const StereoFrame& frame, cv::Point p) {
  const cv::Vec3f n = frame.gt.normals.at<cv::Vec3f>(p);
  return {n[0], n[1], n[2]};
}

RenderOptions NoNoise() {
  RenderOptions options;
  options.noise = false;
  return options;
}

// A 2 cm bright square facing the camera on black, no table and no lights: the intensity
// centroid of a fronto-parallel square is the projection of its centre in both cameras.
TEST(RenderProjection, KnownPointProjectsToExpectedPixelAndDisparity) {
  StereoRig rig;
  rig.camera = PinholeCamera{320, 240, 300, 300, 161.25, 118.5};
  rig.baseline = 0.1;
  rig.world_from_cam = Eigen::Isometry3d(Eigen::Translation3d(0.1, -0.4, 0.5)) *
                       Eigen::AngleAxisd(-2.2, Eigen::Vector3d::UnitX());
  Scene scene;
  scene.rig = rig;
  scene.ambient = 1.0;
  scene.background = Eigen::Vector3f::Zero();
  const Eigen::Vector3d p_in_cam(0.04, -0.03, 0.5);
  Material bright;
  bright.albedo = Eigen::Vector3f::Constant(0.5f);
  bright.specular = 0;
  AddObject(scene, "square", MakeRectangle(0.02, 0.02), bright,
            *rig.world_from_cam * Eigen::Translation3d(p_in_cam));
  RenderOptions options = NoNoise();
  options.samples_per_pixel = 16;
  const StereoFrame frame = RenderStereo(scene, options);

  const Eigen::Vector2d expected_left = rig.camera.Project(p_in_cam);
  const Eigen::Vector2d expected_right = rig.ProjectRight(p_in_cam);
  const Eigen::Vector2d left = WeightedCentroid(LinearGrey(frame.left));
  const Eigen::Vector2d right = WeightedCentroid(LinearGrey(frame.right));
  EXPECT_LT((left - expected_left).cwiseAbs().maxCoeff(), 0.5) << left.transpose();
  EXPECT_LT((right - expected_right).cwiseAbs().maxCoeff(), 0.5) << right.transpose();
  // Tighter than required: the renderer's geometry is exact up to anti-aliasing.
  EXPECT_LT((left - expected_left).norm(), 0.05);
  EXPECT_LT((right - expected_right).norm(), 0.05);
  EXPECT_NEAR(left.x() - right.x(), rig.DisparityFromDepth(p_in_cam.z()), 0.25);
  EXPECT_NEAR(left.y(), right.y(), 0.05);

  const cv::Point centre = Pixel(expected_left);
  EXPECT_EQ(frame.gt.ids.at<std::uint16_t>(centre), GroundTruthObjectId(0));
  EXPECT_NEAR(frame.gt.depth.at<float>(centre), p_in_cam.z(), 1e-4);
  // The square's own +z points away from the camera: ground truth turns it to face the camera.
  EXPECT_GT(NormalAt(frame, centre).dot(-Eigen::Vector3d::UnitZ()), 0.99999);
  EXPECT_EQ(frame.gt.ids.at<std::uint16_t>(0, 0), kGroundTruthNothing);
}

TEST(RenderGroundTruth, TableDepthEqualsRayPlaneIntersection) {
  Material plain;
  Scene scene = MakeTableScene(MakeRig(320, 240, {0.1, -0.6, 0.5}, {0, 0, 0}), plain);
  const StereoFrame frame = RenderStereo(scene, NoNoise());

  const Eigen::Isometry3d world_from_cam = *scene.rig.world_from_cam;
  const Eigen::Vector3d n = world_from_cam.linear().transpose() * Eigen::Vector3d::UnitZ();
  const double d = -n.dot(world_from_cam.inverse().translation());
  ASSERT_TRUE(frame.rig.table_plane_in_cam.has_value());
  EXPECT_LT((*frame.rig.table_plane_in_cam - Eigen::Vector4d(n.x(), n.y(), n.z(), d)).norm(), 1e-9);
  EXPECT_GT(d, 0.0) << "plane normal must point towards the camera";

  int on_table = 0, off_table = 0;
  for (int r = 0; r < 240; r += 17) {
    for (int c = 0; c < 320; c += 23) {
      const Eigen::Vector3d ray = scene.rig.camera.RayZ1(c, r);
      const double s = -d / n.dot(ray);  // z-depth, since ray.z() = 1
      const Eigen::Vector3d hit_in_world = world_from_cam * (s * ray);
      const double margin_x = 0.6 - std::abs(hit_in_world.x());
      const double margin_y = 0.4 - std::abs(hit_in_world.y());
      const float depth = frame.gt.depth.at<float>(r, c);
      const int id = frame.gt.ids.at<std::uint16_t>(r, c);
      if (s > 0 && margin_x > 0.005 && margin_y > 0.005) {
        EXPECT_NEAR(depth, s, 1e-4) << "pixel " << c << "," << r;
        EXPECT_EQ(id, kGroundTruthTable);
        ++on_table;
      } else if (s <= 0 || margin_x < -0.005 || margin_y < -0.005) {
        EXPECT_EQ(depth, 0.0f) << "pixel " << c << "," << r;
        EXPECT_EQ(id, kGroundTruthNothing);
        ++off_table;
      }
    }
  }
  EXPECT_GT(on_table, 100);
  EXPECT_GT(off_table, 5);
}

// Table with a 10 cm cube at the origin, seen from the front (-y) and above.
class BoxOnTable : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    Material plain;
    plain.albedo = Eigen::Vector3f::Constant(0.5f);
    scene_ = new Scene(MakeTableScene(MakeRig(320, 240, {0, -0.6, 0.5}, {0, 0, 0.03}), plain));
    scene_->lights.front().position = {0.4, 0, 0.6};
    scene_->lights.front().radius = 0.04;  // a penumbra several pixels wide
    Material box;
    box.albedo = {0.6f, 0.3f, 0.2f};
    AddObject(*scene_, "cube", MakeBox({0.1, 0.1, 0.1}), box,
              Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.05)));
    frame_ = new StereoFrame(RenderStereo(*scene_, NoNoise()));
  }
  static void TearDownTestSuite() {
    delete frame_;
    delete scene_;
  }
  Eigen::Vector2d Project(const Eigen::Vector3d& p_in_world) const {
    return scene_->rig.camera.Project(InCam(*scene_, p_in_world));
  }
  Eigen::Vector3d NormalInCam(const Eigen::Vector3d& n_in_world) const {
    return scene_->rig.world_from_cam->linear().transpose() * n_in_world;
  }
  static Scene* scene_;
  static StereoFrame* frame_;
};
Scene* BoxOnTable::scene_ = nullptr;
StereoFrame* BoxOnTable::frame_ = nullptr;

TEST_F(BoxOnTable, IdsNormalsAndDepthAgreeWithGeometry) {
  struct Probe {
    Eigen::Vector3d p_in_world;
    Eigen::Vector3d n_in_world;
    int id;
  };
  const std::vector<Probe> probes = {
      {{0.01, 0.02, 0.1}, Eigen::Vector3d::UnitZ(), GroundTruthObjectId(0)},      // box top
      {{-0.01, -0.05, 0.04}, -Eigen::Vector3d::UnitY(), GroundTruthObjectId(0)},  // box front
      {{0.25, -0.15, 0.0}, Eigen::Vector3d::UnitZ(), kGroundTruthTable},          // table
  };
  for (const Probe& probe : probes) {
    const Eigen::Vector2d uv = Project(probe.p_in_world);
    const cv::Point px = Pixel(uv);
    ASSERT_EQ(frame_->gt.ids.at<std::uint16_t>(px), probe.id) << probe.p_in_world.transpose();
    EXPECT_GT(NormalAt(*frame_, px).dot(NormalInCam(probe.n_in_world)), 0.99999)
        << NormalAt(*frame_, px).transpose();
    // Depth at the pixel centre: intersect its ray with the face's plane.
    const Eigen::Vector3d n_cam = NormalInCam(probe.n_in_world);
    const Eigen::Vector3d ray = scene_->rig.camera.RayZ1(px.x, px.y);
    const double z = n_cam.dot(InCam(*scene_, probe.p_in_world)) / n_cam.dot(ray);
    EXPECT_NEAR(frame_->gt.depth.at<float>(px), z, 1e-4);
  }
  // Nothing: the top-left corner ray passes beyond the table's far edge.
  const Eigen::Vector4d plane = *frame_->rig.table_plane_in_cam;
  const Eigen::Vector3d ray = scene_->rig.camera.RayZ1(0, 0);
  const double s = -plane.w() / plane.head<3>().dot(ray);
  const Eigen::Vector3d far_hit = *scene_->rig.world_from_cam * (s * ray);
  ASSERT_TRUE(s < 0 || far_hit.y() > 0.45) << far_hit.transpose();
  EXPECT_EQ(frame_->gt.ids.at<std::uint16_t>(0, 0), kGroundTruthNothing);
  EXPECT_EQ(frame_->gt.depth.at<float>(0, 0), 0.0f);
  EXPECT_EQ(NormalAt(*frame_, {0, 0}), Eigen::Vector3d::Zero());
}

TEST_F(BoxOnTable, NormalsAreUnitAndFaceTheCamera) {
  int hits = 0;
  for (int r = 0; r < frame_->gt.ids.rows; ++r) {
    for (int c = 0; c < frame_->gt.ids.cols; ++c) {
      if (frame_->gt.ids.at<std::uint16_t>(r, c) == kGroundTruthNothing) continue;
      const Eigen::Vector3d n = NormalAt(*frame_, {c, r});
      ASSERT_NEAR(n.norm(), 1.0, 1e-5);
      ASSERT_LT(n.dot(scene_->rig.camera.RayZ1(c, r)), 0.0);
      ASSERT_GT(frame_->gt.depth.at<float>(r, c), 0.0f);
      ++hits;
    }
  }
  EXPECT_GT(hits, 320 * 240 / 2);
}

TEST_F(BoxOnTable, TablePixelInTheBoxShadowIsDarkerThanALitOne) {
  // The light at (0.4, 0, 0.6) throws the cube's shadow towards -x: the line from the light
  // over the top face's centre meets the table at x = -0.08, the far top edge's at x = -0.14.
  const Eigen::Vector3d in_shadow(-0.095, 0, 0), lit(-0.095, -0.2, 0);
  const cv::Mat grey = LinearGrey(frame_->left);
  const double shadow_level = PatchMean(grey, Project(in_shadow));
  const double lit_level = PatchMean(grey, Project(lit));
  EXPECT_LT(shadow_level, 0.5 * lit_level) << shadow_level << " vs " << lit_level;
  ASSERT_EQ(frame_->gt.ids.at<std::uint16_t>(Pixel(Project(in_shadow))), kGroundTruthTable);

  // Without shadow rays the same pixel is lit like its neighbour.
  RenderOptions options = NoNoise();
  options.shadows = false;
  const cv::Mat unshadowed = LinearGrey(RenderStereo(*scene_, options).left);
  EXPECT_GT(PatchMean(unshadowed, Project(in_shadow)), 0.8 * lit_level);
}

// Visibility of the light, V = (image - ambient only) / (unshadowed - ambient only), in the
// cube's penumbra: at 4 samples per pixel it must be close to a 36-sample reference, i.e.
// smooth rather than grainy. One stratified shadow ray per sample gives an RMS error of 0.165
// here; with the extra rays where a packet straddles the penumbra it is about 0.07.
TEST_F(BoxOnTable, PenumbraIsSmoothAtFourSamplesPerPixel) {
  ASSERT_EQ(RenderOptions{}.samples_per_pixel, 4);
  RenderOptions reference_options = NoNoise();
  reference_options.samples_per_pixel = 36;
  const cv::Mat reference = LinearGrey(RenderStereo(*scene_, reference_options).left);
  RenderOptions unshadowed_options = NoNoise();
  unshadowed_options.shadows = false;
  const cv::Mat unshadowed = LinearGrey(RenderStereo(*scene_, unshadowed_options).left);
  Scene unlit = *scene_;
  unlit.lights.clear();
  const cv::Mat ambient = LinearGrey(RenderStereo(unlit, NoNoise()).left);
  const cv::Mat image = LinearGrey(frame_->left);

  double sum2 = 0;
  int n = 0;
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c) {
      if (frame_->gt.ids.at<std::uint16_t>(r, c) != kGroundTruthTable) continue;
      const double direct = unshadowed.at<float>(r, c) - ambient.at<float>(r, c);
      if (direct < 0.05) continue;
      const double v_ref = (reference.at<float>(r, c) - ambient.at<float>(r, c)) / direct;
      if (v_ref < 0.1 || v_ref > 0.9) continue;
      const double v = (image.at<float>(r, c) - ambient.at<float>(r, c)) / direct;
      sum2 += (v - v_ref) * (v - v_ref);
      ++n;
    }
  }
  ASSERT_GT(n, 100) << "no penumbra to measure";
  EXPECT_LT(std::sqrt(sum2 / n), 0.09) << n << " penumbra pixels";
}

// Radiance is albedo * (ambient + sum of E * cos) with E = I / r^2 for a point light and
// E = I for a directional one; a directional light's shadow falls along its direction.
TEST(RenderShading, LambertWithAmbientPointAndDirectionalLights) {
  Material grey;
  grey.albedo = Eigen::Vector3f::Constant(0.4f);
  grey.specular = 0;
  Scene scene = MakeTableScene(MakeRig(320, 240, {0, -0.6, 0.5}, {0, 0, 0.03}), grey);
  scene.lights.clear();
  Light sun;
  sun.type = Light::Type::kDirectional;
  sun.direction = Eigen::Vector3d(-0.5, 0, -1).normalized();
  sun.intensity = 0.5;
  Light bulb;
  bulb.position = {-0.3, -0.2, 0.7};
  bulb.intensity = 0.3;
  bulb.radius = 0;
  scene.lights = {sun, bulb};
  Material box = grey;
  AddObject(scene, "cube", MakeBox({0.1, 0.1, 0.1}), box,
            Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.05)));
  const StereoFrame frame = RenderStereo(scene, NoNoise());
  const cv::Mat grey_image = LinearGrey(frame.left);

  auto expected_on_table = [&](const Eigen::Vector3d& p, bool sun_visible) {
    double e = scene.ambient;
    if (sun_visible) e += sun.intensity * (-sun.direction.z());
    const Eigen::Vector3d to_bulb = bulb.position - p;
    e += bulb.intensity * (to_bulb.z() / to_bulb.norm()) / to_bulb.squaredNorm();
    return 0.4 * e;
  };
  auto measured = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector2d uv = scene.rig.camera.Project(InCam(scene, p));
    return static_cast<double>(grey_image.at<float>(Pixel(uv)));
  };
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.2, -0.15, 0), Eigen::Vector3d(-0.2, -0.15, 0),
                                   Eigen::Vector3d(0.05, -0.3, 0)}) {
    EXPECT_NEAR(measured(p), expected_on_table(p, true), 0.01) << p.transpose();
  }
  // The sun over the cube's top centre (0, 0, 0.1) meets the table at x = -0.05 and over its
  // far top edge at x = -0.1; the bulb at (-0.3, -0.2, 0.7) still sees the point.
  const Eigen::Vector3d in_sun_shadow(-0.075, 0, 0);
  EXPECT_NEAR(measured(in_sun_shadow), expected_on_table(in_sun_shadow, false), 0.01);
}

// A textured plane parallel to the image plane at Z = 0.5 m: with fx = 300 px and B = 0.12 m
// the disparity is exactly 72 px, so right(c - 72) must equal left(c).
TEST(RenderStereoGeometry, FrontoParallelPlaneShiftsByTheDisparity) {
  StereoRig rig;
  rig.camera = PinholeCamera{320, 240, 300, 300, 159.5, 119.5};
  rig.baseline = 0.12;
  rig.world_from_cam = Eigen::Isometry3d::Identity();
  Scene scene;
  scene.rig = rig;
  Light light;
  light.position = {0.05, -0.2, 0.0};
  scene.lights.push_back(light);
  Material textured;
  textured.texture = testing::NoiseTexture(1024, 32, {0.45f, 0.4f, 0.3f}, 0.9f, 21);
  textured.specular = 0;  // a highlight legitimately moves between the eyes
  AddObject(scene, "plane", MakeRectangle(1.0, 0.8), textured,
            Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.5)));
  const StereoFrame frame = RenderStereo(scene, NoNoise());
  const int d = static_cast<int>(std::lround(rig.DisparityFromDepth(0.5)));
  ASSERT_EQ(d, 72);

  auto mean_abs_diff = [&](int shift) {
    cv::Mat l, r;
    frame.left(cv::Rect(80, 0, 320 - 80, 240)).convertTo(l, CV_32F);
    frame.right(cv::Rect(80 - shift, 0, 320 - 80, 240)).convertTo(r, CV_32F);
    return cv::mean(cv::abs(l - r))[0];
  };
  const double right_shift = mean_abs_diff(d);
  const double wrong_shift = mean_abs_diff(d + 2);
  EXPECT_LT(right_shift, 3.0);
  EXPECT_GT(wrong_shift, 4.0 * right_shift) << right_shift << " vs " << wrong_shift;
  if (HasFailure()) {
    const auto dir = testing::ScratchDir();
    cv::imwrite((dir / "left.png").string(), frame.left);
    cv::imwrite((dir / "right.png").string(), frame.right);
  }
}

// Unlit (ambient 1) quads facing the camera: the rendered colour is the albedo itself, so
// texture orientation and vertex-colour interpolation can be read off the image.
TEST(RenderAppearance, TextureOriginIsTopLeftAndVertexColoursInterpolate) {
  Scene scene;
  scene.rig.camera = PinholeCamera{160, 120, 150, 150, 79.5, 59.5};
  scene.rig.world_from_cam = Eigen::Isometry3d::Identity();
  scene.ambient = 1.0;
  scene.background = Eigen::Vector3f::Zero();
  auto texture = std::make_shared<cv::Mat>(2, 2, CV_32FC3);
  texture->at<cv::Vec3f>(0, 0) = {0.5f, 0.0f, 0.0f};  // top-left: red
  texture->at<cv::Vec3f>(0, 1) = {0.0f, 0.5f, 0.0f};  // top-right: green
  texture->at<cv::Vec3f>(1, 0) = {0.0f, 0.0f, 0.5f};  // bottom-left: blue
  texture->at<cv::Vec3f>(1, 1) = {0.5f, 0.5f, 0.5f};
  Material textured;
  textured.texture = texture;
  textured.specular = 0;
  // Turned half a turn about x: the rectangle's +y (the texture's top) is up in the image.
  const Eigen::Isometry3d facing_camera(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  AddObject(scene, "label", MakeRectangle(0.2, 0.2), textured,
            Eigen::Translation3d(-0.11, 0, 0.5) * facing_camera);
  TriangleMesh coloured = MakeRectangle(0.2, 0.2);
  coloured.colours = {
      {0.6f, 0.0f, 0.0f}, {0.0f, 0.6f, 0.0f}, {0.0f, 0.0f, 0.6f}, {0.2f, 0.2f, 0.2f}};
  Material by_vertex;
  by_vertex.albedo = {0.9f, 0.9f, 0.9f};  // must not show: vertex colours take precedence
  by_vertex.specular = 0;
  AddObject(scene, "painted", std::move(coloured), by_vertex,
            Eigen::Translation3d(0.11, 0, 0.5) * facing_camera);
  RenderOptions options = NoNoise();
  options.samples_per_pixel = 16;  // the mean of the samples is the value at the pixel centre
  const StereoFrame frame = RenderStereo(scene, options);

  auto colour_at = [&](const Eigen::Vector3d& p_in_cam) {
    const cv::Vec3b bgr = frame.left.at<cv::Vec3b>(Pixel(scene.rig.camera.Project(p_in_cam)));
    const float* to_linear = SrgbByteToLinearTable();
    return Eigen::Vector3f(to_linear[bgr[2]], to_linear[bgr[1]], to_linear[bgr[0]]);
  };
  const float tol = 0.02f;
  // Quadrant centres of the textured quad (centre x = -0.11): image up is -y in the camera.
  EXPECT_LT((colour_at({-0.16, -0.05, 0.5}) - Eigen::Vector3f(0.5f, 0, 0)).norm(), tol)
      << colour_at({-0.16, -0.05, 0.5}).transpose();
  EXPECT_LT((colour_at({-0.06, -0.05, 0.5}) - Eigen::Vector3f(0, 0.5f, 0)).norm(), tol);
  EXPECT_LT((colour_at({-0.16, 0.05, 0.5}) - Eigen::Vector3f(0, 0, 0.5f)).norm(), tol);
  EXPECT_LT((colour_at({-0.06, 0.05, 0.5}) - Eigen::Vector3f(0.5f, 0.5f, 0.5f)).norm(), tol);
  // The painted quad's centre lies on the diagonal between vertices 0 and 2.
  EXPECT_LT((colour_at({0.11, 0, 0.5}) - Eigen::Vector3f(0.3f, 0, 0.3f)).norm(), tol)
      << colour_at({0.11, 0, 0.5}).transpose();
}

class DemoLike : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new Scene(testing::MakeDemoLikeScene(320, 240));
    frame_ = new StereoFrame(RenderStereo(*scene_, RenderOptions{}));
  }
  static void TearDownTestSuite() {
    delete frame_;
    delete scene_;
  }
  static Scene* scene_;
  static StereoFrame* frame_;
};
Scene* DemoLike::scene_ = nullptr;
StereoFrame* DemoLike::frame_ = nullptr;

// One thread against two and three, each asked for explicitly: the default (all cores) is one
// thread on a one-core runner, which would compare a single thread with itself. TBB would also
// cap an arena at the machine's core count; the global limit is raised so the arenas really
// get two and three threads on any machine.
TEST_F(DemoLike, SameSeedAndOptionsGiveIdenticalPixelsForAnyThreadCount) {
  const tbb::global_control allow(tbb::global_control::max_allowed_parallelism, 3);
  auto render = [&](int threads) {
    RenderOptions options;
    options.threads = threads;
    return RenderStereo(*scene_, options);
  };
  const StereoFrame one = render(1);
  for (int threads : {2, 3}) {
    const StereoFrame many = render(threads);
    SCOPED_TRACE(std::to_string(threads) + " threads against 1");
    ASSERT_EQ(many.left.size(), one.left.size());
    EXPECT_EQ(cv::norm(many.left, one.left, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(many.right, one.right, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(many.gt.depth, one.gt.depth, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(many.gt.ids, one.gt.ids, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(many.gt.normals, one.gt.normals, cv::NORM_INF), 0.0);
  }
  // The suite's frame used the default thread count.
  EXPECT_EQ(cv::norm(frame_->left, one.left, cv::NORM_INF), 0.0);
}

TEST_F(DemoLike, ADifferentSeedChangesTheNoiseButNotTheGroundTruth) {
  Scene other = *scene_;
  other.seed = scene_->seed + 1;
  const StereoFrame frame = RenderStereo(other, RenderOptions{});
  cv::Mat diff;
  cv::absdiff(frame.left, frame_->left, diff);
  const double changed = cv::countNonZero(diff.reshape(1)) / static_cast<double>(diff.total() * 3);
  EXPECT_GT(changed, 0.5);
  EXPECT_EQ(cv::norm(frame.gt.depth, frame_->gt.depth, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(frame.gt.ids, frame_->gt.ids, cv::NORM_INF), 0.0);
}

TEST_F(DemoLike, ExposureLooksLikeACameraImage) {
  WriteStereoFrame(testing::ScratchDir(), *frame_);
  for (const cv::Mat* image : {&frame_->left, &frame_->right}) {
    cv::Mat grey;
    cv::cvtColor(*image, grey, cv::COLOR_BGR2GRAY);
    std::vector<unsigned char> levels(grey.begin<unsigned char>(), grey.end<unsigned char>());
    std::sort(levels.begin(), levels.end());
    const int median = levels[levels.size() / 2];
    EXPECT_GT(median, 60);
    EXPECT_LT(median, 200);
    EXPECT_LT(cv::countNonZero(grey >= 254) / static_cast<double>(grey.total()), 0.01);
    EXPECT_LT(cv::countNonZero(grey <= 4) / static_cast<double>(grey.total()), 0.01);
  }
  // Every object and the table are in view.
  for (int id : {kGroundTruthTable, GroundTruthObjectId(0), GroundTruthObjectId(1),
                 GroundTruthObjectId(2)}) {
    EXPECT_GT(cv::countNonZero(frame_->gt.ids == id), 200) << "id " << id;
  }
}

// Every sample count renders the same picture up to anti-aliasing differences: grids for
// square counts and N-rooks for the others (and the 8-ray packets then straddle pixels).
TEST_F(DemoLike, AnySampleCountConvergesToTheSameImage) {
  RenderOptions reference_options = NoNoise();
  reference_options.samples_per_pixel = 16;
  const StereoFrame reference = RenderStereo(*scene_, reference_options);
  for (int spp : {1, 3, 7, 9}) {
    RenderOptions options = NoNoise();
    options.samples_per_pixel = spp;
    const StereoFrame frame = RenderStereo(*scene_, options);
    cv::Mat diff;
    cv::absdiff(frame.left, reference.left, diff);
    const double mean_diff = cv::mean(diff.reshape(1))[0];
    EXPECT_LT(mean_diff, spp == 1 ? 4.5 : 1.5) << spp << " samples per pixel";
    EXPECT_EQ(cv::norm(frame.gt.ids, reference.gt.ids, cv::NORM_INF), 0.0);
  }
}

// Noise on a flat grey table: (noisy - clean) has the model's standard deviation, zero mean,
// and is independent between the eyes.
TEST(RenderNoise, AdditiveAndShotNoiseHaveTheModelsSigma) {
  Material grey;
  grey.albedo = Eigen::Vector3f::Constant(0.3f);
  grey.specular = 0;
  Scene scene = MakeTableScene(MakeRig(160, 120, {0, -0.25, 0.6}, {0, 0, 0}), grey);
  scene.noise.sigma = 2.0;
  scene.noise.shot_gain = 0.05;
  RenderOptions clean_options = NoNoise();
  const StereoFrame clean = RenderStereo(scene, clean_options);
  const StereoFrame noisy = RenderStereo(scene, RenderOptions{});
  double sum = 0, sum2 = 0, expected_var = 0, cross = 0;
  int n = 0;
  for (int r = 0; r < clean.left.rows; ++r) {
    for (int c = 0; c < clean.left.cols; ++c) {
      for (int ch = 0; ch < 3; ++ch) {
        const double level = clean.left.at<cv::Vec3b>(r, c)[ch];
        if (level < 20 || level > 235) continue;  // clipping would shrink the spread
        const double dl = noisy.left.at<cv::Vec3b>(r, c)[ch] - level;
        const double dr = noisy.right.at<cv::Vec3b>(r, c)[ch] - clean.right.at<cv::Vec3b>(r, c)[ch];
        sum += dl;
        sum2 += dl * dl;
        cross += dl * dr;
        // Quantisation of the clean image adds 1/12 level^2 of variance.
        expected_var += 4.0 + 0.05 * level + 1.0 / 12.0;
        ++n;
      }
    }
  }
  ASSERT_GT(n, 10000);
  const double mean = sum / n;
  const double var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 0.1);
  EXPECT_NEAR(std::sqrt(var), std::sqrt(expected_var / n), 0.1 * std::sqrt(expected_var / n));
  EXPECT_LT(std::abs(cross / n) / var, 0.05) << "left and right noise must be independent";
}

TEST(RenderOptionsCheck, RejectsNonsenseNamingTheField) {
  auto field_of = [](const RenderOptions& options) -> std::string {
    try {
      options.Check();
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), "--set");
      return e.field();
    }
    return "";
  };
  RenderOptions options;
  EXPECT_EQ(field_of(options), "");
  options.samples_per_pixel = 0;
  EXPECT_EQ(field_of(options), "render.spp");
  options.samples_per_pixel = 257;
  EXPECT_EQ(field_of(options), "render.spp");
  options.samples_per_pixel = 256;
  EXPECT_EQ(field_of(options), "");
  options.threads = -1;
  EXPECT_EQ(field_of(options), "render.threads");
  options.threads = 0;
  options.exposure = 0;
  EXPECT_EQ(field_of(options), "render.exposure");
  options.exposure = std::nan("");
  EXPECT_EQ(field_of(options), "render.exposure");

  std::vector<OptionOverride> overrides = {ParseOverride("render.spp=9")};
  RenderOptions overridden;
  ApplyOverrides("render", overrides, overridden);
  EXPECT_EQ(overridden.samples_per_pixel, 9);
}

TEST(RenderInputErrors, BadOptionsAndBrokenScenesThrowInputError) {
  Material plain;
  const Scene good = MakeTableScene(MakeRig(32, 24, {0, -0.6, 0.5}, {0, 0, 0}), plain);
  RenderOptions bad;
  bad.samples_per_pixel = 0;
  EXPECT_THROW(RenderStereo(good, bad), InputError);
  bad = RenderOptions{};
  bad.threads = -2;
  EXPECT_THROW(RenderStereo(good, bad), InputError);

  Scene no_pose = good;
  no_pose.rig.world_from_cam.reset();
  EXPECT_THROW(RenderStereo(no_pose, RenderOptions{}), InputError);

  Scene bad_index = good;
  AddObject(bad_index, "broken", MakeBox({0.1, 0.1, 0.1}), plain, Eigen::Isometry3d::Identity());
  bad_index.objects[0].parts[0].mesh.triangles[3] = {0, 1, 24};
  try {
    RenderStereo(bad_index, RenderOptions{});
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "objects/0/parts/0/triangles");
  }

  Scene bad_texture = good;
  bad_texture.table.part.material.texture = std::make_shared<cv::Mat>(4, 4, CV_8UC3);
  EXPECT_THROW(RenderStereo(bad_texture, RenderOptions{}), InputError);

  Scene bad_normals = good;
  bad_normals.table.part.mesh.normals.pop_back();
  EXPECT_THROW(RenderStereo(bad_normals, RenderOptions{}), InputError);
}

// Values no loader would accept, in a Scene built in code: each is an InputError naming the
// field before any ray reaches Embree (which asserts on rays beyond 1.8e18 and aborts).
TEST(RenderInputErrors, NonFiniteAndFarValuesNeverReachEmbree) {
  Material plain;
  Scene good = MakeTableScene(MakeRig(32, 24, {0, -0.6, 0.5}, {0, 0, 0}), plain);
  AddObject(good, "box", MakeBox({0.1, 0.1, 0.1}), plain, Eigen::Isometry3d::Identity());
  good.lights.at(0).radius = 0.02;
  const auto field_of = [](const Scene& s) -> std::string {
    try {
      RenderStereo(s, RenderOptions{});
    } catch (const InputError& e) {
      return e.field();
    }
    return "(rendered)";
  };
  EXPECT_EQ(field_of(good), "(rendered)");

  Scene far_light = good;
  far_light.lights[0].position.z() = -9223372036854775808.0;
  EXPECT_EQ(field_of(far_light), "lights/0/position");
  Scene nan_light = good;
  nan_light.lights[0].position.x() = std::nan("");
  EXPECT_EQ(field_of(nan_light), "lights/0/position");
  Scene inf_radius = good;
  inf_radius.lights[0].radius = std::numeric_limits<double>::infinity();
  EXPECT_EQ(field_of(inf_radius), "lights/0/radius");
  Scene zero_direction = good;
  zero_direction.lights[0].type = Light::Type::kDirectional;
  zero_direction.lights[0].direction.setZero();
  EXPECT_EQ(field_of(zero_direction), "lights/0/direction");
  Scene nan_intensity = good;
  nan_intensity.lights[0].intensity = std::nan("");
  EXPECT_EQ(field_of(nan_intensity), "lights/0/intensity");

  Scene far_camera = good;
  far_camera.rig.world_from_cam->translation().z() = -9223372036854775808.0;
  EXPECT_EQ(field_of(far_camera), "camera");
  Scene not_rigid = good;
  not_rigid.rig.world_from_cam->linear() *= 2.0;
  EXPECT_EQ(field_of(not_rigid), "camera");
  Scene tiny_focal = good;
  tiny_focal.rig.camera.fx = 1e-30;
  EXPECT_EQ(field_of(tiny_focal), "camera");
  Scene nan_centre = good;
  nan_centre.rig.camera.cy = std::nan("");
  EXPECT_EQ(field_of(nan_centre), "camera");
  Scene huge_image = good;
  huge_image.rig.camera.width = huge_image.rig.camera.height = 100000;
  EXPECT_EQ(field_of(huge_image), "camera");
  Scene nan_baseline = good;
  nan_baseline.rig.baseline = std::nan("");
  EXPECT_EQ(field_of(nan_baseline), "camera/baseline");

  Scene far_vertex = good;
  far_vertex.objects[0].parts[0].mesh.vertices[0].x() = 1e30f;
  EXPECT_EQ(field_of(far_vertex), "objects/0/parts/0/vertices");
  Scene far_object = good;
  far_object.objects[0].world_from_object.translation().y() = 1e20;
  EXPECT_EQ(field_of(far_object), "objects/0/parts/0/vertices");
  Scene nan_normal = good;
  nan_normal.objects[0].parts[0].mesh.normals[2].y() = std::nanf("");
  EXPECT_EQ(field_of(nan_normal), "objects/0/parts/0/normals");
  Scene inf_uv = good;
  inf_uv.objects[0].parts[0].mesh.uvs.assign(
      inf_uv.objects[0].parts[0].mesh.vertices.size(),
      Eigen::Vector2f(std::numeric_limits<float>::infinity(), 0));
  EXPECT_EQ(field_of(inf_uv), "objects/0/parts/0/uvs");
  Scene nan_ambient = good;
  nan_ambient.ambient = std::nan("");
  EXPECT_EQ(field_of(nan_ambient), "ambient");
}

}  // namespace
}  // namespace ecvgrasp
