// SPDX-License-Identifier: MIT
#include "tests/edges/edge_gt.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>

namespace ecvgrasp::testing {

double NearestSurfaceDepthError(const cv::Mat& depth, double u, double v, double z, int r) {
  const int cu = static_cast<int>(std::lround(u)), cv_ = static_cast<int>(std::lround(v));
  double best = 1e9;
  for (int dv = -r; dv <= r; ++dv) {
    for (int du = -r; du <= r; ++du) {
      const int x = cu + du, y = cv_ + dv;
      if (x < 0 || y < 0 || x >= depth.cols || y >= depth.rows) continue;
      const float d = depth.at<float>(y, x);
      if (d > 0) best = std::min(best, std::abs(z - d));
    }
  }
  return best;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 1e9;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

std::array<Edge3D, 4> TopEdgesInCam(const Scene& scene, int object) {
  const SceneObject& box = scene.objects[object];
  const Eigen::Matrix3d r = box.world_from_object.linear();
  // The object axis nearest the world's up and its sign; the other two span the face.
  int up = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::abs(r(2, i)) > std::abs(r(2, up))) up = i;
  }
  const double sign = r(2, up) > 0 ? 1 : -1;
  const int u = (up + 1) % 3, v = (up + 2) % 3;
  const Eigen::Vector3d h = box.shape.box_size / 2;
  auto corner = [&](double su, double sv) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    c[up] = sign * h[up];
    c[u] = su * h[u];
    c[v] = sv * h[v];
    return c;
  };
  const std::array<Eigen::Vector3d, 4> c = {corner(-1, -1), corner(1, -1), corner(1, 1),
                                            corner(-1, 1)};
  const Eigen::Isometry3d cam_from_object =
      scene.rig.world_from_cam->inverse() * box.world_from_object;
  std::array<Edge3D, 4> out;
  for (int k = 0; k < 4; ++k) out[k] = {cam_from_object * c[k], cam_from_object * c[(k + 1) % 4]};
  return out;
}

namespace {
bool Seen(const Eigen::Vector3d& p, const StereoFrame& frame) {
  const PinholeCamera& cam = frame.rig.camera;
  const Eigen::Vector2d uv = cam.Project(p);
  if (!cam.Contains(uv.x(), uv.y())) return false;
  return NearestSurfaceDepthError(frame.gt.depth, uv.x(), uv.y(), p.z(), 1) < 0.002;
}
}  // namespace

std::vector<Eigen::Vector3d> VisibleSamples(const Edge3D& e, const StereoFrame& frame,
                                            double margin, double step) {
  std::vector<Eigen::Vector3d> out;
  const double len = (e.b - e.a).norm();
  for (double s = margin; s <= len - margin; s += step) {
    const Eigen::Vector3d p = e.a + s / len * (e.b - e.a);
    if (Seen(p, frame)) out.push_back(p);
  }
  return out;
}

bool MidpointVisible(const Edge3D& e, const StereoFrame& frame) {
  return Seen(0.5 * (e.a + e.b), frame);
}

std::vector<Eigen::Vector3d> VisibleRimSamples(const Scene& scene, int object,
                                               const StereoFrame& frame, double step) {
  const SceneObject& can = scene.objects[object];
  const Eigen::Isometry3d cam_from_object =
      scene.rig.world_from_cam->inverse() * can.world_from_object;
  const double r = can.shape.radius;
  const int n = std::max(8, static_cast<int>(std::ceil(2 * M_PI * r / step)));
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    const Eigen::Vector3d p =
        cam_from_object * Eigen::Vector3d(r * std::cos(a), r * std::sin(a), can.shape.height / 2);
    if (Seen(p, frame)) out.push_back(p);
  }
  return out;
}

std::pair<int, double> BestCover(const std::vector<Contour>& contours,
                                 const std::vector<Eigen::Vector3d>& samples, double tol) {
  int best = -1;
  double best_fraction = 0;
  for (size_t c = 0; c < contours.size(); ++c) {
    int covered = 0;
    for (const Eigen::Vector3d& s : samples) {
      for (const Eigen::Vector3d& p : contours[c].points) {
        if ((p - s).norm() < tol) {
          ++covered;
          break;
        }
      }
    }
    const double f = samples.empty() ? 0 : covered / static_cast<double>(samples.size());
    if (f > best_fraction) {
      best_fraction = f;
      best = static_cast<int>(c);
    }
  }
  return {best, best_fraction};
}

std::string CoverMap(const std::vector<Contour>& contours,
                     const std::vector<Eigen::Vector3d>& samples, double tol, int best) {
  std::string out;
  for (const Eigen::Vector3d& s : samples) {
    char c = '.';
    for (size_t k = 0; k < contours.size() && c != '#'; ++k) {
      for (const Eigen::Vector3d& p : contours[k].points) {
        if ((p - s).norm() < tol) {
          c = static_cast<int>(k) == best ? '#' : 'c';
          break;
        }
      }
    }
    out += c;
  }
  return out;
}

int ContourObject(const Contour& c, const StereoFrame& frame, bool table_votes) {
  std::map<int, int> votes;
  for (const Eigen::Vector3d& p : c.points) {
    const Eigen::Vector2d uv = frame.rig.camera.Project(p);
    // The pixel whose surface depth is nearest the point's: on an occluding edge the window
    // shows both surfaces, and the point belongs to the one it lies on.
    int id = 0;
    double best_error = 1e9;
    for (int dv = -2; dv <= 2; ++dv) {
      for (int du = -2; du <= 2; ++du) {
        const int x = static_cast<int>(std::lround(uv.x())) + du;
        const int y = static_cast<int>(std::lround(uv.y())) + dv;
        if (x < 0 || y < 0 || x >= frame.gt.ids.cols || y >= frame.gt.ids.rows) continue;
        const float d = frame.gt.depth.at<float>(y, x);
        if (!(d > 0) || std::abs(d - p.z()) >= best_error) continue;
        best_error = std::abs(d - p.z());
        id = frame.gt.ids.at<uint16_t>(y, x);
      }
    }
    if (id >= 2) ++votes[id - 2];
    if (id == 1 && table_votes) ++votes[-1];
  }
  int best = -1, n = 0;
  for (const auto& [id, count] : votes) {
    if (count > n) {
      best = id;
      n = count;
    }
  }
  return best;
}

bool HasPair(const std::vector<ContourPair>& pairs, int a, int b) {
  for (const ContourPair& p : pairs) {
    if ((p.a.value == a && p.b.value == b) || (p.a.value == b && p.b.value == a)) return true;
  }
  return false;
}

}  // namespace ecvgrasp::testing
