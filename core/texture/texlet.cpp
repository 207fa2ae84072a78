// SPDX-License-Identifier: MIT
#include "core/texture/texlet.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <opencv2/core/utility.hpp>

#include "core/common/errors.h"
#include "core/common/units.h"
#include "core/geometry/colour.h"
#include "core/geometry/plane.h"

namespace ecvgrasp {

namespace {

void Fail(const char* field, const std::string& what) {
  throw InputError("--set", std::string("texlets.") + field, what);
}

bool InUnit(double x) { return x >= 0 && x <= 1; }

const double kInvSqrt3 = 1.0 / std::sqrt(3.0);
// Pixels whose SGBM disparities share most of their matching window (the default 5 x 5 block).
// Pixels of a cell whose SGBM disparities count as one sample: neighbours share most of their
// matching window and aggregation paths. 5 makes the predicted normal noise match the measured
// one on the scale suite at 0.6 m (8 deg median at 640x480); the disparity_sigma floor makes it
// grow with distance as measured (48 deg at 3 m), where SGBM's smoothing hides the noise from
// the residuals.
constexpr double kCorrelatedPixels = 5;

}  // namespace

void TexletOptions::Check() const {
  if (!(cell_radius >= 2 && cell_radius <= 64)) {
    Fail("cell_radius", fmt::format("must be in [2, 64] px, got {}", cell_radius));
  }
  if (!InUnit(min_valid_fraction)) Fail("min_valid_fraction", "must be in [0, 1]");
  if (!InUnit(min_cell_fraction)) Fail("min_cell_fraction", "must be in [0, 1]");
  if (!(inlier_tolerance > 0)) Fail("inlier_tolerance", "must be > 0 px");
  if (!InUnit(min_inlier_fraction)) Fail("min_inlier_fraction", "must be in [0, 1]");
  if (!(normal_support >= 1 && normal_support <= 4)) {
    Fail("normal_support", fmt::format("must be in [1, 4] cell radii, got {}", normal_support));
  }
  if (!(link_max_spacings > 0)) Fail("link_max_spacings", "must be > 0");
  if (!(link_max_step_spacings > 0)) Fail("link_max_step_spacings", "must be > 0");
  if (!(link_max_angle_deg > 0 && link_max_angle_deg <= 180)) {
    Fail("link_max_angle_deg", "must be in (0, 180] deg");
  }
  if (!(normal_support_rms_ratio >= 1 && std::isfinite(normal_support_rms_ratio))) {
    Fail("normal_support_rms_ratio", fmt::format("must be >= 1, got {}", normal_support_rms_ratio));
  }
  if (!(normal_support_position_sigmas >= 0 && std::isfinite(normal_support_position_sigmas))) {
    Fail("normal_support_position_sigmas",
         fmt::format("must be >= 0, got {}", normal_support_position_sigmas));
  }
  if (!(disparity_sigma >= 0 && std::isfinite(disparity_sigma))) {
    Fail("disparity_sigma", fmt::format("must be >= 0 px, got {}", disparity_sigma));
  }
  if (!(slant_gradient_noise >= 0 && std::isfinite(slant_gradient_noise))) {
    Fail("slant_gradient_noise", fmt::format("must be >= 0, got {}", slant_gradient_noise));
  }
  if (!(link_noise_sigmas >= 0 && std::isfinite(link_noise_sigmas))) {
    Fail("link_noise_sigmas", fmt::format("must be >= 0, got {}", link_noise_sigmas));
  }
}

bool Texlet::operator==(const Texlet& o) const {
  return id == o.id && grid_row == o.grid_row && grid_col == o.grid_col &&
         cell_centre == o.cell_centre && pixel == o.pixel && colour == o.colour &&
         disparity == o.disparity && valid_fraction == o.valid_fraction && position == o.position &&
         normal == o.normal && confidence == o.confidence && plane_rms == o.plane_rms &&
         depth_sigma == o.depth_sigma && normal_sigma == o.normal_sigma &&
         grid_neighbours == o.grid_neighbours && neighbours == o.neighbours &&
         surfling == o.surfling && on_table == o.on_table;
}

std::ostream& operator<<(std::ostream& os, const Texlet& t) {
  return os << "Texlet{id " << t.id << ", cell (" << t.grid_row << "," << t.grid_col << "), px ("
            << t.pixel.x() << "," << t.pixel.y() << "), d " << t.disparity << ", p ["
            << t.position.transpose() << "], n [" << t.normal.transpose() << "], "
            << t.neighbours.size() << " links, surfling " << t.surfling
            << (t.on_table ? ", on table" : "") << "}";
}

HexGrid HexGrid::For(int width, int height, const TexletOptions& options) {
  HexGrid g;
  g.radius = options.cell_radius * width / 1280.0;
  g.col_pitch = std::sqrt(3.0) * g.radius;
  g.row_pitch = 1.5 * g.radius;
  g.cols = std::max(1, static_cast<int>(std::ceil(width / g.col_pitch)));
  g.rows = std::max(1, static_cast<int>(std::ceil(height / g.row_pitch)));
  return g;
}

Eigen::Vector2d HexGrid::Centre(int row, int col) const {
  const double shift = (row & 1) ? 0.5 * col_pitch : 0.0;
  return {0.5 * col_pitch + col * col_pitch + shift - 0.5, 0.5 * row_pitch + row * row_pitch - 0.5};
}

void HexGrid::Neighbour(int row, int col, int k, int& nrow, int& ncol) const {
  // Offset coordinates with odd rows shifted right by half a pitch.
  static constexpr int kEven[6][2] = {{0, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}, {1, 0}};
  static constexpr int kOdd[6][2] = {{0, 1}, {-1, 1}, {-1, 0}, {0, -1}, {1, 0}, {1, 1}};
  const int(*d)[2] = (row & 1) ? kOdd : kEven;
  nrow = row + d[k][0];
  ncol = col + d[k][1];
}

namespace {
// Nearest integer, halves up; cheaper than std::lround in the per-pixel path.
inline int RoundInt(double x) {
  const double y = x + 0.5;
  const int i = static_cast<int>(y);
  return y < i ? i - 1 : i;
}
}  // namespace

void HexGrid::CellOf(double u, double v, int& row, int& col) const {
  const int r0 = RoundInt((v + 0.5 - 0.5 * row_pitch) / row_pitch);
  double best = 1e300;
  row = 0;
  col = 0;
  for (int r = r0 - 1; r <= r0 + 1; ++r) {
    const double shift = (r & 1) ? 0.5 * col_pitch : 0.0;
    const int c = RoundInt((u + 0.5 - 0.5 * col_pitch - shift) / col_pitch);
    const Eigen::Vector2d centre = Centre(r, c);
    const double d2 = (centre - Eigen::Vector2d(u, v)).squaredNorm();
    if (d2 < best) {
      best = d2;
      row = r;
      col = c;
    }
  }
}

std::vector<Eigen::Vector2d> HexGrid::Polygon(int row, int col) const {
  std::vector<Eigen::Vector2d> corners;
  const Eigen::Vector2d c = Centre(row, col);
  for (int k = 0; k < 6; ++k) {
    const double a = (90.0 + 60.0 * k) * kDegToRad;
    corners.emplace_back(c.x() + radius * std::cos(a), c.y() + radius * std::sin(a));
  }
  return corners;
}

double GridSpacingAt(const HexGrid& grid, const StereoRig& rig, double z) {
  return grid.col_pitch * z / rig.camera.fx;
}

double BeyondNoise(double x, double noise) {
  return std::sqrt(std::max(0.0, x * x - noise * noise));
}

TexletLinkTest TestTexletLink(const Texlet& t, const Texlet& o, const HexGrid& grid,
                              const StereoRig& rig, const TexletOptions& options,
                              TexletLinkMeasure* measure) {
  const Eigen::Vector3d mid = 0.5 * (t.position + o.position);
  const double spacing = GridSpacingAt(grid, rig, mid.z());
  const double dist = (t.position - o.position).norm();
  const double step = std::abs(t.normal.dot(mid - t.position) - o.normal.dot(mid - o.position));
  const double angle = std::acos(std::clamp(t.normal.dot(o.normal), -1.0, 1.0));
  // The pair's own noise: depth noise moves the centres (distance, step), normal noise tilts
  // the planes (angle, and the step over half the distance between them).
  const double k = options.link_noise_sigmas;
  // The lever of a normal's tilt: the centres' distance along the planes, not across them.
  const Eigen::Vector3d n_mean = (t.normal + o.normal).normalized();
  const Eigen::Vector3d along =
      (o.position - t.position) - n_mean.dot(o.position - t.position) * n_mean;
  const double in_plane = along.norm();
  const double depth_var = t.depth_sigma * t.depth_sigma + o.depth_sigma * o.depth_sigma;
  const double normal_var = t.normal_sigma * t.normal_sigma + o.normal_sigma * o.normal_sigma;
  const double dist_s = BeyondNoise(dist, k * std::sqrt(depth_var)) / spacing;
  // The angle's allowance is at most link_max_angle_deg itself (a limit of at most 1.41 times
  // it): a texlet's normal says little at 3 m, but a box's 90 deg fold must stay cut, else a
  // side joins the table along its bottom edge (lying_box face 5 at 1280x960).
  const double angle_deg = BeyondNoise(angle, std::min(k * std::sqrt(normal_var),
                                                       options.link_max_angle_deg * kDegToRad)) *
                           kRadToDeg;
  const double step_s =
      BeyondNoise(step, k * std::sqrt(depth_var + 0.25 * in_plane * in_plane * normal_var)) /
      spacing;
  if (measure) {
    measure->distance_spacings = dist_s;
    measure->angle_deg = angle_deg;
    measure->step_spacings = step_s;
  }
  if (dist_s > options.link_max_spacings) return TexletLinkTest::kDistance;
  if (options.link_use_orientation && angle_deg > options.link_max_angle_deg) {
    return TexletLinkTest::kNormalAngle;
  }
  if (step_s > options.link_max_step_spacings) return TexletLinkTest::kStep;
  return TexletLinkTest::kPass;
}

namespace {

// Least-squares disparity plane d = a (u - u0) + b (v - v0) + k over the listed pixels.
struct DisparityPlane {
  double a = 0, b = 0, k = 0;
  double u0 = 0, v0 = 0;
  Eigen::Matrix3d normal_matrix = Eigen::Matrix3d::Zero();  // A^T A of the fit, rows (du, dv, 1)
  bool ok = false;
  double At(double u, double v) const { return a * (u - u0) + b * (v - v0) + k; }
};

struct CellPixel {
  float u, v, d;
};

DisparityPlane FitDisparityPlane(const std::vector<CellPixel>& px, const std::vector<char>& use,
                                 double u0, double v0) {
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  int n = 0;
  for (size_t i = 0; i < px.size(); ++i) {
    if (!use[i]) continue;
    const Eigen::Vector3d row(px[i].u - u0, px[i].v - v0, 1.0);
    ata += row * row.transpose();
    atb += row * px[i].d;
    ++n;
  }
  DisparityPlane p;
  p.u0 = u0;
  p.v0 = v0;
  if (n < 3) return p;
  Eigen::LDLT<Eigen::Matrix3d> ldlt(ata);
  if (ldlt.info() != Eigen::Success || std::abs(ata.determinant()) < 1e-9) return p;
  const Eigen::Vector3d x = ldlt.solve(atb);
  if (!x.allFinite()) return p;
  p.a = x(0);
  p.b = x(1);
  p.k = x(2);
  p.normal_matrix = ata;
  p.ok = true;
  return p;
}

// The variance of one sample of a plane fit's residuals (ss over n pixels, 3 parameters), at
// least floor^2, times the pixels counted as one sample (kCorrelatedPixels, capped at n).
double SampleVariance(double ss, int n, double floor) {
  return std::max(ss / std::max(1, n - 3), floor * floor) * std::min<double>(n, kCorrelatedPixels);
}

// The covariance (of a, b, k) that the slant adds to a disparity plane fitted within a reach of
// reach_radii cell radii: noise * |g|^2 / reach on each gradient component
// (TexletOptions::slant_gradient_noise).
Eigen::Matrix3d SlantCovariance(const DisparityPlane& plane, double noise, double reach_radii) {
  const double s = noise * (plane.a * plane.a + plane.b * plane.b) / reach_radii;
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  c(0, 0) = c(1, 1) = s * s;
  return c;
}

// The 3D normal (unit, towards the camera) of a disparity plane and its direction's standard
// deviation (rad) from the plane's covariance `cov` (of a, b, k). false when degenerate.
bool NormalOfPlane(const DisparityPlane& plane, const Eigen::Matrix3d& cov, const StereoRig& rig,
                   const Eigen::Vector3d& position, Eigen::Vector3d& normal, double& normal_sigma) {
  const PinholeCamera& cam = rig.camera;
  // d + doffs = a (u - cx) + b (v - cy) + c0 on the 3D plane n.x + e = 0 gives
  // n ~ (a, b fy / fx, c0 / fx).
  const double c0 = plane.At(cam.cx, cam.cy) + rig.doffs;
  const Eigen::Vector3d v(plane.a, plane.b * cam.fy / cam.fx, c0 / cam.fx);
  if (!(v.norm() > 0) || !v.allFinite()) return false;
  normal = v.normalized();
  if (normal.dot(position) > 0) normal = -normal;
  // v = jac (a, b, k) + const, c0 = a (cx - u0) + b (cy - v0) + k + doffs.
  Eigen::Matrix3d jac;
  jac << 1, 0, 0, 0, cam.fy / cam.fx, 0, (cam.cx - plane.u0) / cam.fx, (cam.cy - plane.v0) / cam.fx,
      1 / cam.fx;
  const Eigen::Matrix3d across =
      Eigen::Matrix3d::Identity() - v.normalized() * v.normalized().transpose();
  const double tilt_var = (across * jac * cov * jac.transpose() * across).trace();
  normal_sigma = std::sqrt(std::max(0.0, tilt_var)) / v.norm();
  return std::isfinite(normal_sigma);
}

}  // namespace

std::vector<Texlet> ExtractTexlets(const cv::Mat& left_bgr, const cv::Mat& disparity,
                                   const StereoRig& rig, const TexletOptions& options) {
  options.Check();
  CV_Assert(left_bgr.type() == CV_8UC3 && disparity.type() == CV_32FC1 &&
            left_bgr.size() == disparity.size());
  const HexGrid grid = HexGrid::For(left_bgr.cols, left_bgr.rows, options);
  const int ncells = grid.rows * grid.cols;

  const float* lut = SrgbByteToLinearTable();
  const double full_area = 1.5 * std::sqrt(3.0) * grid.radius * grid.radius;
  // One cell's texlet; false when the cell has too little matched, planar support.
  auto make_texlet = [&](int cell, std::vector<CellPixel>& px, std::vector<char>& use,
                         std::vector<float>& ds, Texlet& out) -> bool {
    // The cell's pixels: those strictly inside its hexagon (the Voronoi cell of the hex
    // lattice), and on its boundary those whose nearest centre it is.
    const int row = cell / grid.cols, col = cell % grid.cols;
    const Eigen::Vector2d centre = grid.Centre(row, col);
    const double half_width = 0.5 * grid.col_pitch;
    const int u0 = std::max(0, static_cast<int>(std::floor(centre.x() - half_width)));
    const int u1 =
        std::min(left_bgr.cols - 1, static_cast<int>(std::ceil(centre.x() + half_width)));
    const int v0 = std::max(0, static_cast<int>(std::floor(centre.y() - grid.radius)));
    const int v1 =
        std::min(left_bgr.rows - 1, static_cast<int>(std::ceil(centre.y() + grid.radius)));
    px.clear();
    int n = 0;
    Eigen::Vector3d colour = Eigen::Vector3d::Zero();
    for (int v = v0; v <= v1; ++v) {
      const cv::Vec3b* bgr_row = left_bgr.ptr<cv::Vec3b>(v);
      const float* d_row = disparity.ptr<float>(v);
      const double dy = std::abs(v - centre.y());
      for (int u = u0; u <= u1; ++u) {
        const double dx = std::abs(u - centre.x());
        const bool inside = dx < half_width - 1e-6 && dx * kInvSqrt3 + dy < grid.radius - 1e-6;
        if (!inside) {
          int r, c;
          grid.CellOf(u, v, r, c);
          if (r != row || c != col) continue;
        }
        ++n;
        const cv::Vec3b bgr = bgr_row[u];
        colour += Eigen::Vector3d(lut[bgr[2]], lut[bgr[1]], lut[bgr[0]]);
        const float d = d_row[u];
        if (std::isfinite(d) && d + rig.doffs > 0) {  // a depth in front of the cameras
          px.push_back({static_cast<float>(u), static_cast<float>(v), d});
        }
      }
    }
    if (n < options.min_cell_fraction * full_area || n < 3) return false;
    const double valid_fraction = static_cast<double>(px.size()) / n;
    if (valid_fraction < options.min_valid_fraction || px.size() < 3) return false;

    // Robust disparity: the median, then a plane through the pixels near it, then a refit on
    // the plane's inliers. A plane in disparity space is a plane in 3D (d = f B / z is affine
    // in (u, v) on a 3D plane), and the matcher's noise is isotropic there.
    ds.resize(px.size());
    for (size_t i = 0; i < px.size(); ++i) ds[i] = px[i].d;
    std::nth_element(ds.begin(), ds.begin() + ds.size() / 2, ds.end());
    const double median = ds[ds.size() / 2];
    // Wide first gate: a slanted face changes disparity by up to ~0.6 px per px.
    const double gate = std::max(2.0 * options.inlier_tolerance, 0.6 * grid.radius);
    use.assign(px.size(), 0);
    for (size_t i = 0; i < px.size(); ++i) use[i] = std::abs(px[i].d - median) <= gate;
    DisparityPlane plane = FitDisparityPlane(px, use, centre.x(), centre.y());
    if (!plane.ok) return false;
    for (int pass = 0; pass < 2; ++pass) {
      for (size_t i = 0; i < px.size(); ++i) {
        use[i] = std::abs(px[i].d - plane.At(px[i].u, px[i].v)) <= options.inlier_tolerance;
      }
      plane = FitDisparityPlane(px, use, centre.x(), centre.y());
      if (!plane.ok) break;
    }
    if (!plane.ok) return false;
    int inliers = 0;
    double ss = 0;
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    for (size_t i = 0; i < px.size(); ++i) {
      if (!use[i]) continue;
      ++inliers;
      centroid += Eigen::Vector2d(px[i].u, px[i].v);
      ss += std::pow(px[i].d - plane.At(px[i].u, px[i].v), 2);
    }
    const double inlier_fraction = static_cast<double>(inliers) / px.size();
    if (inlier_fraction < options.min_inlier_fraction || inliers < 3) return false;
    centroid /= inliers;
    const double d_at = plane.At(centroid.x(), centroid.y());
    if (!(d_at + rig.doffs > 0)) return false;  // in front of the cameras

    Texlet t;
    t.grid_row = row;
    t.grid_col = col;
    t.cell_centre = centre;
    t.pixel = centroid;
    t.colour = (colour / n).cast<float>();
    t.disparity = d_at;
    t.valid_fraction = valid_fraction;
    t.position = rig.Triangulate(centroid.x(), centroid.y(), d_at);
    t.confidence = valid_fraction * inlier_fraction;
    t.plane_rms = std::sqrt(ss / inliers);
    // The plane's covariance: residual variance (at least disparity_sigma^2) times (A^T A)^-1,
    // times the pixels counted as one sample (kCorrelatedPixels, capped at the inliers), plus the
    // slant's gradient noise (slant_gradient_noise), which the residuals do not show.
    const double sigma2 = SampleVariance(ss, inliers, options.disparity_sigma);
    Eigen::Matrix3d cov = sigma2 * plane.normal_matrix.inverse();
    if (options.slant_gradient_noise > 0) {
      cov += SlantCovariance(plane, options.slant_gradient_noise, 1.0);
    }
    const Eigen::Vector3d at(centroid.x() - centre.x(), centroid.y() - centre.y(), 1.0);
    t.depth_sigma =
        t.position.z() * std::sqrt(std::max(0.0, at.dot(cov * at))) / (d_at + rig.doffs);
    if (!NormalOfPlane(plane, cov, rig, t.position, t.normal, t.normal_sigma)) {
      return false;
    }
    // Adaptive normal support: while the normal's noise is more than the links' angle test
    // can allow for (link_noise_sigmas of it above link_max_angle_deg), refit the plane to the
    // valid pixels within a reach growing by half a cell radius up to normal_support radii that
    // lie on the latest plane (within inlier_tolerance), while that plane fits about as well as
    // the cell's (normal_support_rms_ratio); the wider plane is pinned to the cell's disparity
    // at its centroid (until normal_support_position_sigmas, below, lets it move).
    const double cell_var =
        std::max(ss / std::max(1, inliers - 3), options.disparity_sigma * options.disparity_sigma);
    const double max_sigma =
        options.link_max_angle_deg * kDegToRad / std::max(1.0, options.link_noise_sigmas);
    DisparityPlane wide = plane;
    Eigen::Matrix3d wide_cov = cov;
    bool grew = false;
    for (double reach_radii = std::min(1.5, options.normal_support);
         t.normal_sigma > max_sigma && reach_radii > 1;
         reach_radii = reach_radii < options.normal_support
                           ? std::min(reach_radii + 0.5, options.normal_support)
                           : 0) {
      const double reach = reach_radii * grid.radius;
      px.clear();
      const int w0 = std::max(0, static_cast<int>(std::floor(centre.x() - reach)));
      const int w1 = std::min(left_bgr.cols - 1, static_cast<int>(std::ceil(centre.x() + reach)));
      const int h0 = std::max(0, static_cast<int>(std::floor(centre.y() - reach)));
      const int h1 = std::min(left_bgr.rows - 1, static_cast<int>(std::ceil(centre.y() + reach)));
      for (int v = h0; v <= h1; ++v) {
        const float* d_row = disparity.ptr<float>(v);
        for (int u = w0; u <= w1; ++u) {
          const double du = u - centre.x(), dv = v - centre.y();
          if (du * du + dv * dv > reach * reach) continue;
          const float d = d_row[u];
          if (std::isfinite(d) && d + rig.doffs > 0 &&
              std::abs(d - wide.At(u, v)) <= options.inlier_tolerance) {
            px.push_back({static_cast<float>(u), static_cast<float>(v), d});
          }
        }
      }
      use.assign(px.size(), 1);
      const DisparityPlane next = FitDisparityPlane(px, use, centre.x(), centre.y());
      if (!next.ok) break;
      double wide_ss = 0;
      for (const CellPixel& q : px) wide_ss += std::pow(q.d - next.At(q.u, q.v), 2);
      // A plane over the wider region that fits worse than the cell's reaches over a fold.
      const double wide_var = wide_ss / std::max<double>(1, px.size() - 3);
      if (wide_var > std::pow(options.normal_support_rms_ratio, 2) * cell_var) {
        break;
      }
      Eigen::Matrix3d next_cov =
          SampleVariance(wide_ss, static_cast<int>(px.size()), options.disparity_sigma) *
          next.normal_matrix.inverse();
      if (options.slant_gradient_noise > 0) {
        next_cov += SlantCovariance(next, options.slant_gradient_noise, reach_radii);
      }
      DisparityPlane pinned = next;  // through the cell's own disparity at its centroid
      pinned.k = d_at - next.a * (centroid.x() - centre.x()) - next.b * (centroid.y() - centre.y());
      Eigen::Vector3d normal;
      double normal_sigma = 0;
      if (!NormalOfPlane(pinned, next_cov, rig, t.position, normal, normal_sigma)) {
        break;
      }
      wide = next;
      wide_cov = next_cov;
      grew = true;
      t.normal = normal;
      t.normal_sigma = normal_sigma;
    }
    // The wider plane's disparity at the centroid, where it agrees with the cell's within
    // normal_support_position_sigmas of the cell's own noise: its many pixels average out noise
    // the cell alone cannot (and a plane that disagrees more took in another surface).
    if (grew && options.normal_support_position_sigmas > 0) {
      const double d_wide = wide.At(centroid.x(), centroid.y());
      const double cell_sigma = std::sqrt(std::max(0.0, at.dot(cov * at)));
      const Eigen::Vector3d wide_at(centroid.x() - wide.u0, centroid.y() - wide.v0, 1.0);
      Eigen::Vector3d normal;
      double normal_sigma = 0;
      if (std::abs(d_wide - d_at) <= options.normal_support_position_sigmas * cell_sigma &&
          d_wide + rig.doffs > 0 &&
          NormalOfPlane(wide, wide_cov, rig, t.position, normal, normal_sigma)) {
        t.disparity = d_wide;
        t.position = rig.Triangulate(centroid.x(), centroid.y(), d_wide);
        t.depth_sigma = t.position.z() * std::sqrt(std::max(0.0, wide_at.dot(wide_cov * wide_at))) /
                        (d_wide + rig.doffs);
        t.normal = normal;
        t.normal_sigma = normal_sigma;
      }
    }
    out = std::move(t);
    return true;
  };
  // Cells are independent: fill per-cell slots in parallel, then number them in cell order so
  // the output does not depend on the thread count.
  std::vector<Texlet> slots(ncells);
  std::vector<char> made(ncells, 0);
  cv::parallel_for_(cv::Range(0, ncells), [&](const cv::Range& range) {
    std::vector<CellPixel> px;
    std::vector<char> use;
    std::vector<float> ds;
    for (int cell = range.start; cell < range.end; ++cell) {
      made[cell] = make_texlet(cell, px, use, ds, slots[cell]) ? 1 : 0;
    }
  });
  std::vector<Texlet> texlets;
  std::vector<int> texlet_of_cell(ncells, -1);
  for (int cell = 0; cell < ncells; ++cell) {
    if (!made[cell]) continue;
    slots[cell].id = TexletId(static_cast<int>(texlets.size()));
    texlet_of_cell[cell] = slots[cell].id.value;
    texlets.push_back(std::move(slots[cell]));
  }

  // Grid neighbours, then the 3D links that survive.
  for (Texlet& t : texlets) {
    for (int k = 0; k < kHexDirections; ++k) {
      int nr, nc;
      grid.Neighbour(t.grid_row, t.grid_col, k, nr, nc);
      if (!grid.Contains(nr, nc)) continue;
      const int j = texlet_of_cell[nr * grid.cols + nc];
      if (j < 0) continue;
      t.grid_neighbours[k] = TexletId(j);
      if (TestTexletLink(t, texlets[j], grid, rig, options) != TexletLinkTest::kPass) continue;
      t.neighbours.push_back(TexletId(j));
    }
    std::sort(t.neighbours.begin(), t.neighbours.end());
  }
  return texlets;
}

}  // namespace ecvgrasp
