// SPDX-License-Identifier: MIT
#include "core/edges/primitives.h"

#include <fmt/format.h>
#include <opencv2/core/hal/interface.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <opencv2/imgproc.hpp>
#include <tuple>
#include <vector>

#include "core/common/units.h"
#include "core/geometry/colour.h"

namespace ecvgrasp {
namespace {

// Radial profile of the band-pass: a log-Gabor times a steep low-pass that keeps the filter
// away from the Nyquist frequency (where the odd Riesz parts cannot be represented).
double RadialFilter(double r, double wavelength, double bandwidth) {
  if (r <= 0) return 0;
  const double f0 = 1.0 / wavelength;
  const double lb = std::log(bandwidth);
  const double lr = std::log(r / f0);
  const double log_gabor = std::exp(-(lr * lr) / (2 * lb * lb));
  // (r / 0.45)^30 by repeated squaring: ^2 ^4 ^8 ^16, then ^16 * ^8 * ^4 * ^2.
  const double q2 = (r / 0.45) * (r / 0.45), q4 = q2 * q2, q8 = q4 * q4, q16 = q8 * q8;
  const double low_pass = 1.0 / (1.0 + q16 * q8 * q4 * q2);
  return log_gabor * low_pass;
}

// Amplitude of the filter's response at an ideal grey step of contrast 1, so amplitudes are in
// step-contrast units independent of wavelength and bandwidth. The monogenic signal of a
// straight edge reduces to the 1D analytic signal with the same radial profile.
double StepAmplitude(double wavelength, double bandwidth) {
  static std::mutex mutex;
  static std::map<std::pair<double, double>, double> cache;
  std::lock_guard<std::mutex> lock(mutex);
  const auto key = std::make_pair(wavelength, bandwidth);
  const auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  const int n = 2048;
  // Square wave: 0 on [0, n/2), 1 on [n/2, n); the step at n/2 is centred on a pixel (0.5).
  cv::Mat signal(1, n, CV_64F);
  for (int x = 0; x < n; ++x) signal.at<double>(x) = x < n / 2 ? 0.0 : 1.0;
  signal.at<double>(n / 2) = 0.5;
  signal.at<double>(0) = 0.5;
  cv::Mat spectrum;
  cv::dft(signal, spectrum, cv::DFT_COMPLEX_OUTPUT | cv::DFT_ROWS);
  cv::Mat even_spec = spectrum.clone(), odd_spec = spectrum.clone();
  for (int x = 0; x < n; ++x) {
    const double u = (x <= n / 2 ? x : x - n) / static_cast<double>(n);
    const double g = RadialFilter(std::abs(u), wavelength, bandwidth);
    const cv::Vec2d f = spectrum.at<cv::Vec2d>(x);
    even_spec.at<cv::Vec2d>(x) = f * g;
    // i * sign(u) * g * F
    const double s = (x == 0 || x == n / 2) ? 0.0 : (u > 0 ? 1.0 : -1.0);
    odd_spec.at<cv::Vec2d>(x) = cv::Vec2d(-f[1], f[0]) * (s * g);
  }
  cv::Mat even, odd;
  cv::idft(even_spec, even, cv::DFT_SCALE | cv::DFT_REAL_OUTPUT | cv::DFT_ROWS);
  cv::idft(odd_spec, odd, cv::DFT_SCALE | cv::DFT_REAL_OUTPUT | cv::DFT_ROWS);
  const double e = even.at<double>(n / 2), o = odd.at<double>(n / 2);
  const double a = std::sqrt(e * e + o * o);
  cache[key] = a;
  return a;
}

// The band-pass and its two Riesz parts sampled on a w x h DFT grid, normalised to
// step-contrast units: channels (g, g * u / |u|, g * v / |u|), with the odd parts zero on the
// Nyquist row and column (a real signal cannot carry them there). Both images of a pair (and
// every frame of a size) share it.
//
// Frequencies (u, v) with u = x / w for x <= w / 2, else (x - w) / w (likewise v). The bank is
// even in u and v, its odd parts odd: column x > w / 2 holds column w - x's values with the u part
// negated, row y > h / 2 row h - y's with the v part negated, which are exactly the values
// computed there (IEEE negation is exact). So only the quarter x <= w / 2, y <= h / 2 is kept
// (a quarter of the memory, whose fresh pages are a good part of this stage's time), and
// BankRow reads a full row out of it.
struct FilterBank {
  int w = 0, h = 0;
  cv::Mat quarter;  // (h / 2 + 1) x (w / 2 + 1), CV_32FC3
};

std::shared_ptr<const FilterBank> MakeFilterBank(int w, int h, double wavelength,
                                                 double bandwidth) {
  static std::mutex mutex;
  static std::map<std::tuple<int, int, double, double>, std::shared_ptr<const FilterBank>> cache;
  const auto key = std::make_tuple(w, h, wavelength, bandwidth);
  // Held while the bank is made: the two images of a pair ask at once, and one makes it.
  std::lock_guard<std::mutex> lock(mutex);
  const auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  const double norm = 1.0 / StepAmplitude(wavelength, bandwidth);
  auto bank = std::make_shared<FilterBank>();
  bank->w = w;
  bank->h = h;
  const int half_w = w / 2, half_h = h / 2;
  bank->quarter.create(half_h + 1, half_w + 1, CV_32FC3);
  cv::parallel_for_(cv::Range(0, half_h + 1), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      const double vy = y / static_cast<double>(h);
      const bool nyquist_row = (h % 2 == 0 && y == half_h);
      cv::Vec3f* row = bank->quarter.ptr<cv::Vec3f>(y);
      for (int x = 0; x <= half_w; ++x) {
        const double ux = x / static_cast<double>(w);
        const double r = std::sqrt(ux * ux + vy * vy);
        if (r == 0) {
          row[x] = cv::Vec3f(0, 0, 0);
          continue;
        }
        const bool nyquist_col = (w % 2 == 0 && x == half_w);
        const double g = RadialFilter(r, wavelength, bandwidth) * norm;
        row[x] =
            cv::Vec3f(static_cast<float>(g), nyquist_col ? 0.0f : static_cast<float>(g * ux / r),
                      nyquist_row ? 0.0f : static_cast<float>(g * vy / r));
      }
    }
  });
  if (cache.size() >= 8) cache.clear();  // a handful of image sizes per process at most
  cache[key] = bank;
  return bank;
}

// Row y of the full w x h bank, written into `out` (w values).
void BankRow(const FilterBank& bank, int y, cv::Vec3f* out) {
  const int half_w = bank.w / 2, half_h = bank.h / 2;
  const bool mirrored_row = y > half_h;
  const cv::Vec3f* q = bank.quarter.ptr<cv::Vec3f>(mirrored_row ? bank.h - y : y);
  for (int x = 0; x <= half_w; ++x) {
    out[x] = mirrored_row ? cv::Vec3f(q[x][0], q[x][1], -q[x][2]) : q[x];
  }
  for (int x = half_w + 1; x < bank.w; ++x) {
    const cv::Vec3f& m = out[bank.w - x];
    out[x] = cv::Vec3f(m[0], -m[1], m[2]);
  }
}

// Pixel-locking correction of the 3-point log-amplitude peak fit. Across an axis-aligned edge
// the fit sees the energy profile at exact pixel centres, and that profile is sharper than a
// parabola in log: the fit pulls the estimate towards the pixel centre by up to ~0.1 px. The
// same 1D model as StepAmplitude (a box-sampled step at a known sub-pixel position, filtered)
// gives the fitted offset as a function of the true one; inverting that table corrects it.
// Returns pairs (fitted offset, true offset), fitted offsets increasing.
std::shared_ptr<const std::vector<std::pair<double, double>>> PeakFitTable(double wavelength,
                                                                           double bandwidth) {
  static std::mutex mutex;
  static std::map<std::pair<double, double>,
                  std::shared_ptr<const std::vector<std::pair<double, double>>>>
      cache;
  const auto key = std::make_pair(wavelength, bandwidth);
  {
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = cache.find(key);
    if (it != cache.end()) return it->second;
  }
  const int n = 1024;
  std::vector<double> g(n), sign(n);
  for (int x = 0; x < n; ++x) {
    const double u = (x <= n / 2 ? x : x - n) / static_cast<double>(n);
    g[x] = RadialFilter(std::abs(u), wavelength, bandwidth);
    sign[x] = (x == 0 || x == n / 2) ? 0.0 : (u > 0 ? 1.0 : -1.0);
  }
  auto table = std::make_shared<std::vector<std::pair<double, double>>>();
  for (int k = -50; k <= 50; ++k) {
    const double s = k / 100.0;  // true offset of the step from pixel n / 2
    const double x0 = n / 2 + s;
    cv::Mat signal(1, n, CV_64F);
    for (int x = 0; x < n; ++x) {
      // Rising edge at x0, falling edge n / 2 away (periodic), pixel x covering [x-0.5, x+0.5).
      const double rise = std::clamp(x + 0.5 - x0, 0.0, 1.0);
      const double fall = std::clamp(x + 0.5 - (x0 - n / 2), 0.0, 1.0);
      signal.at<double>(x) = rise + (1 - fall);
    }
    cv::Mat spectrum;
    cv::dft(signal, spectrum, cv::DFT_COMPLEX_OUTPUT | cv::DFT_ROWS);
    cv::Mat even_spec = spectrum.clone(), odd_spec = spectrum.clone();
    for (int x = 0; x < n; ++x) {
      const cv::Vec2d f = spectrum.at<cv::Vec2d>(x);
      even_spec.at<cv::Vec2d>(x) = f * g[x];
      odd_spec.at<cv::Vec2d>(x) = cv::Vec2d(-f[1], f[0]) * (sign[x] * g[x]);
    }
    cv::Mat even, odd;
    cv::idft(even_spec, even, cv::DFT_SCALE | cv::DFT_REAL_OUTPUT | cv::DFT_ROWS);
    cv::idft(odd_spec, odd, cv::DFT_SCALE | cv::DFT_REAL_OUTPUT | cv::DFT_ROWS);
    auto log_amp = [&](int x) {
      const double e = even.at<double>(x), o = odd.at<double>(x);
      return 0.5 * std::log(e * e + o * o);
    };
    const int c = n / 2;  // the sample nearest the edge for |s| <= 0.5
    const double lm = log_amp(c - 1), l0 = log_amp(c), lp = log_amp(c + 1);
    const double denom = lm - 2 * l0 + lp;
    const double t = denom < -1e-12 ? 0.5 * (lm - lp) / denom : 0.0;
    table->emplace_back(t, s);
  }
  std::sort(table->begin(), table->end());
  std::lock_guard<std::mutex> lock(mutex);
  cache[key] = table;
  return table;
}

// True offset for a fitted one by linear interpolation in the table.
double CorrectPeakFit(const std::vector<std::pair<double, double>>& table, double t) {
  if (t <= table.front().first) return table.front().second;
  if (t >= table.back().first) return table.back().second;
  const auto hi = std::lower_bound(table.begin(), table.end(), std::make_pair(t, -1e9));
  const auto lo = hi - 1;
  const double w = (t - lo->first) / std::max(1e-12, hi->first - lo->first);
  return lo->second + w * (hi->second - lo->second);
}

// std::lround for finite |v| < 2^31 (pixel coordinates), inline: half away from zero. The
// truncation is exact and so is v minus it. libm's lround call was a tenth of the straightness
// pass below.
inline int RoundToInt(double v) {
  const int i = static_cast<int>(v);
  const double f = v - i;
  return f >= 0.5 ? i + 1 : (f <= -0.5 ? i - 1 : i);
}

inline float Bilinear(const cv::Mat& m, double x, double y) {
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const int xa = std::clamp(x0, 0, m.cols - 1), xb = std::clamp(x0 + 1, 0, m.cols - 1);
  const int ya = std::clamp(y0, 0, m.rows - 1), yb = std::clamp(y0 + 1, 0, m.rows - 1);
  const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
  const float* ra = m.ptr<float>(ya);
  const float* rb = m.ptr<float>(yb);
  return (1 - fy) * ((1 - fx) * ra[xa] + fx * ra[xb]) + fy * ((1 - fx) * rb[xa] + fx * rb[xb]);
}

// Linear RGB, bilinear between the four pixels of an 8-bit sRGB BGR image, each converted
// through `lut` (SrgbByteToLinearTable): the values of LinearRgbFromBgr(bgr) at those pixels,
// without converting the whole image for a few samples per primitive.
Eigen::Vector3f BilinearRgb(const cv::Mat& bgr, const float* lut, double x, double y) {
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const int xa = std::clamp(x0, 0, bgr.cols - 1), xb = std::clamp(x0 + 1, 0, bgr.cols - 1);
  const int ya = std::clamp(y0, 0, bgr.rows - 1), yb = std::clamp(y0 + 1, 0, bgr.rows - 1);
  const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
  auto at = [&](int r, int c) {
    const cv::Vec3b v = bgr.at<cv::Vec3b>(r, c);
    return Eigen::Vector3f(lut[v[2]], lut[v[1]], lut[v[0]]);
  };
  return (1 - fy) * ((1 - fx) * at(ya, xa) + fx * at(ya, xb)) +
         fy * ((1 - fx) * at(yb, xa) + fx * at(yb, xb));
}

}  // namespace

Eigen::Vector3f SampleColour(const cv::Mat& bgr, const float* lut, const Eigen::Vector2d& centre,
                             const Eigen::Vector2d& tangent) {
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  for (int k = -1; k <= 1; ++k) {
    const Eigen::Vector2d p = centre + k * tangent;
    sum += BilinearRgb(bgr, lut, p.x(), p.y());
  }
  return sum / 3.0f;
}

namespace {

struct Candidate {
  float amplitude;
  float x, y;    // sub-pixel position
  int px, py;    // pixel it was found at
  float nx, ny;  // unit normal of the structure tensor at the pixel (sign arbitrary)
  bool i1d = false;
  float priority = 0;  // placement order (see ExtractPrimitives)
};

// Orientation and position from a total-least-squares line through the sub-pixel edge points
// (the non-maximum-suppression candidates) within `radius` of `centre` that lie on the
// primitive's line and share its orientation. Averaging the positions of ~2 * radius points
// along the edge is several times more accurate under noise than the local structure tensor,
// and the 3D direction from two back-projected planes amplifies 2D orientation errors. The
// position moves across the edge onto the fitted line (along the edge it stays): one pixel's
// amplitude peak is noisy by a tenth of a pixel on weak or fine texture, which is 0.5% of the
// depth at 2 m for a 640 px camera; the line through ~2 * radius points is not (issue 11).
// On a curved outline of radius R the line sits radius^2 / (6 R) inside the curve (0.1 px for
// R = 100 px at 1280 px wide).
struct RefinedLine {
  double orientation;
  Eigen::Vector2d position;
};
RefinedLine RefineLine(const std::vector<std::vector<Candidate>>& per_row, const cv::Mat& index,
                       const Eigen::Vector2d& centre, double orientation, double radius) {
  const Eigen::Vector2d t(std::cos(orientation), std::sin(orientation));
  const Eigen::Vector2d n(-t.y(), t.x());
  const int y0 = std::max(0, static_cast<int>(std::floor(centre.y() - radius)));
  const int y1 = std::min(index.rows - 1, static_cast<int>(std::ceil(centre.y() + radius)));
  const int x0 = std::max(0, static_cast<int>(std::floor(centre.x() - radius)));
  const int x1 = std::min(index.cols - 1, static_cast<int>(std::ceil(centre.x() + radius)));
  // First and second moments of the accepted points (relative to the centre).
  double count = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  for (int y = y0; y <= y1; ++y) {
    const int* idx = index.ptr<int>(y);
    for (int x = x0; x <= x1; ++x) {
      if (idx[x] == 0) continue;
      const Candidate& c = per_row[y][idx[x] - 1];
      const Eigen::Vector2d d = Eigen::Vector2d(c.x, c.y) - centre;
      if (d.squaredNorm() > radius * radius) continue;
      if (std::abs(d.dot(n)) > 1.0 + 0.15 * std::abs(d.dot(t))) continue;
      // Same orientation within 20 degrees: |normal . n| >= cos 20.
      if (std::abs(c.nx * n.x() + c.ny * n.y()) < 0.9397) continue;
      count += 1;
      sx += d.x();
      sy += d.y();
      sxx += d.x() * d.x();
      sxy += d.x() * d.y();
      syy += d.y() * d.y();
    }
  }
  const RefinedLine unchanged{orientation, centre};
  if (count < 5) return unchanged;
  Eigen::Matrix2d cov;
  cov(0, 0) = sxx - sx * sx / count;
  cov(0, 1) = cov(1, 0) = sxy - sx * sy / count;
  cov(1, 1) = syy - sy * sy / count;
  // Major axis of a 2x2 covariance: half the angle of (cxx - cyy, 2 cxy).
  double o = 0.5 * std::atan2(2 * cov(0, 1), cov(0, 0) - cov(1, 1));
  // Only accept a fit that is actually elongated along the edge.
  const double tr = cov.trace(), det = cov(0, 0) * cov(1, 1) - cov(0, 1) * cov(1, 0);
  const double disc = std::sqrt(std::max(0.0, tr * tr / 4 - det));
  const double l_max = tr / 2 + disc, l_min = tr / 2 - disc;
  if (!(l_max > 9 * std::max(l_min, 1e-12))) return unchanged;
  const Eigen::Vector2d normal(-std::sin(o), std::cos(o));
  const Eigen::Vector2d mean(sx / count, sy / count);
  if (o < 0) o += kPi;
  if (o >= kPi) o -= kPi;
  return RefinedLine{o, centre + normal * mean.dot(normal)};
}

}  // namespace

const char* ToString(IntrinsicDimension d) {
  switch (d) {
    case IntrinsicDimension::kI0D:
      return "i0D";
    case IntrinsicDimension::kI1D:
      return "i1D";
    case IntrinsicDimension::kI2D:
      return "i2D";
  }
  return "?";
}

Eigen::Vector2d EdgePrimitive2D::Tangent() const {
  return {std::cos(orientation), std::sin(orientation)};
}
Eigen::Vector2d EdgePrimitive2D::Normal() const {
  return {-std::sin(orientation), std::cos(orientation)};
}

bool EdgePrimitive2D::operator==(const EdgePrimitive2D& o) const {
  return position == o.position && orientation == o.orientation && phase == o.phase &&
         amplitude == o.amplitude && coherence == o.coherence && confidence == o.confidence &&
         length == o.length && kind == o.kind && colour_left == o.colour_left &&
         colour_middle == o.colour_middle && colour_right == o.colour_right;
}

std::ostream& operator<<(std::ostream& os, const EdgePrimitive2D& p) {
  return os << fmt::format(
             "EdgePrimitive2D{{{} at ({:.2f}, {:.2f}) px, orientation {:.1f} deg, phase {:.1f} "
             "deg, amplitude {:.3f}, coherence {:.2f}, confidence {:.2f}}}",
             ToString(p.kind), p.position.x(), p.position.y(), p.orientation * 180 / kPi,
             p.phase * 180 / kPi, p.amplitude, p.coherence, p.confidence);
}

void PrimitiveOptions::Check() const {
  auto fail = [](const char* field, const std::string& what) {
    throw InputError("--set", std::string("primitives.") + field, what);
  };
  if (!(reference_width >= 16)) fail("reference_width", "must be >= 16 px");
  if (!(wavelength >= 3 && wavelength <= 64)) fail("wavelength", "must be in [3, 64] px");
  if (!(bandwidth > 0.2 && bandwidth < 0.95)) fail("bandwidth", "must be in (0.2, 0.95)");
  if (!(tensor_sigma > 0 && tensor_sigma <= 20)) fail("tensor_sigma", "must be in (0, 20] px");
  if (!(i0d_amplitude > 0 && i0d_amplitude < 1)) fail("i0d_amplitude", "must be in (0, 1)");
  if (!(i1d_coherence >= 0 && i1d_coherence <= 1)) fail("i1d_coherence", "must be in [0, 1]");
  if (!(spacing >= 1 && spacing <= 100)) fail("spacing", "must be in [1, 100] px");
  if (!(parallel_offset > 0 && parallel_offset <= spacing)) {
    fail("parallel_offset", "must be in (0, spacing] px");
  }
  if (!(length > 0 && length <= 100)) fail("length", "must be in (0, 100] px");
  if (!(colour_offset > 0 && colour_offset <= 30)) fail("colour_offset", "must be in (0, 30] px");
  if (!(border >= 0 && border <= 200)) fail("border", "must be in [0, 200] px");
  if (!(line_fit_radius > 0 && line_fit_radius <= 50))
    fail("line_fit_radius", "must be in (0, 50] px");
  if (!(full_confidence_amplitude > 0)) fail("full_confidence_amplitude", "must be > 0");
}

cv::Mat GreyFromBgr(const cv::Mat& bgr) {
  cv::Mat grey, out;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  grey.convertTo(out, CV_32F, 1.0 / 255.0);
  return out;
}

cv::Mat LinearRgbFromBgr(const cv::Mat& bgr) {
  const float* lut = SrgbByteToLinearTable();
  cv::Mat out(bgr.size(), CV_32FC3);
  for (int r = 0; r < bgr.rows; ++r) {
    const cv::Vec3b* in = bgr.ptr<cv::Vec3b>(r);
    cv::Vec3f* o = out.ptr<cv::Vec3f>(r);
    for (int c = 0; c < bgr.cols; ++c)
      o[c] = cv::Vec3f(lut[in[c][2]], lut[in[c][1]], lut[in[c][0]]);
  }
  return out;
}

MonogenicSignal ComputeMonogenic(const cv::Mat& grey, double wavelength, double bandwidth,
                                 double tensor_sigma) {
  CV_Assert(grey.type() == CV_32FC1 && !grey.empty());
  // Pad by mirroring so the periodic DFT sees no artificial step at the image border.
  const int pad = static_cast<int>(std::ceil(2 * wavelength)) + 2;
  const int w = cv::getOptimalDFTSize(grey.cols + 2 * pad);
  const int h = cv::getOptimalDFTSize(grey.rows + 2 * pad);
  cv::Mat padded;
  cv::copyMakeBorder(grey, padded, pad, h - grey.rows - pad, pad, w - grey.cols - pad,
                     cv::BORDER_REFLECT_101);
  const double mean = cv::mean(grey)[0];
  padded -= mean;

  cv::Mat spectrum;
  cv::dft(padded, spectrum, cv::DFT_COMPLEX_OUTPUT);
  // Each buffer goes as soon as it is dead, so the next one reuses its pages: fresh pages (each
  // one faulted in and zeroed by the kernel) are a good part of this stage's time.
  padded.release();
  const std::shared_ptr<const FilterBank> bank = MakeFilterBank(w, h, wavelength, bandwidth);

  // Spectra of (even + i odd_x) and of odd_y: even = G F, odd_j = i (u_j / |u|) G F, so
  // even + i odd_x has spectrum G F - (u / |u|) G F, and odd_y (a real signal) i (v / |u|) G F.
  // The first replaces F in place (each element is read before it is written): one spectrum
  // fewer of fresh memory per image.
  cv::Mat& spec_a = spectrum;
  cv::Mat spec_b(h, w, CV_32FC2);
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
    std::vector<cv::Vec3f> bank_row(w);
    for (int y = rows.start; y < rows.end; ++y) {
      cv::Vec2f* f = spectrum.ptr<cv::Vec2f>(y);
      BankRow(*bank, y, bank_row.data());
      const cv::Vec3f* g = bank_row.data();
      cv::Vec2f* b = spec_b.ptr<cv::Vec2f>(y);
      for (int x = 0; x < w; ++x) {
        const cv::Vec2f fx = f[x];
        b[x] = cv::Vec2f(-fx[1], fx[0]) * g[x][2];
        f[x] = fx * (g[x][0] - g[x][1]);
      }
    }
  });
  // (even + i odd_x) replaces its spectrum in place, as above.
  cv::Mat& out_a = spec_a;
  cv::Mat out_b;
  cv::idft(spec_a, out_a, cv::DFT_SCALE);
  cv::idft(spec_b, out_b, cv::DFT_SCALE | cv::DFT_REAL_OUTPUT);  // conjugate-symmetric input
  spec_b.release();

  // The three components and the amplitude.
  MonogenicSignal m;
  m.even.create(grey.size(), CV_32F);
  m.odd_x.create(grey.size(), CV_32F);
  m.odd_y.create(grey.size(), CV_32F);
  m.amplitude.create(grey.size(), CV_32F);
  cv::parallel_for_(cv::Range(0, grey.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      const cv::Vec2f* a = out_a.ptr<cv::Vec2f>(y + pad) + pad;
      const float* b = out_b.ptr<float>(y + pad) + pad;
      float* e = m.even.ptr<float>(y);
      float* ox = m.odd_x.ptr<float>(y);
      float* oy = m.odd_y.ptr<float>(y);
      float* amp = m.amplitude.ptr<float>(y);
      for (int x = 0; x < grey.cols; ++x) {
        e[x] = a[x][0];
        ox[x] = a[x][1];
        oy[x] = b[x];
        const float xx = ox[x] * ox[x], yy = oy[x] * oy[x];
        amp[x] = std::sqrt(e[x] * e[x] + xx + yy);
      }
    }
  });
  spectrum.release();
  out_b.release();
  // The tensor products, in the pages the spectra left.
  cv::Mat ox2(grey.size(), CV_32F), oy2(grey.size(), CV_32F), oxy(grey.size(), CV_32F);
  cv::parallel_for_(cv::Range(0, grey.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      const float* ox = m.odd_x.ptr<float>(y);
      const float* oy = m.odd_y.ptr<float>(y);
      float* pxx = ox2.ptr<float>(y);
      float* pyy = oy2.ptr<float>(y);
      float* pxy = oxy.ptr<float>(y);
      for (int x = 0; x < grey.cols; ++x) {
        pxx[x] = ox[x] * ox[x];
        pyy[x] = oy[x] * oy[x];
        pxy[x] = ox[x] * oy[x];
      }
    }
  });

  // The tensor is blurred in place (OpenCV's separable filter reads through row buffers).
  const cv::Size ksize(0, 0);
  cv::Mat &jxx = ox2, &jyy = oy2, &jxy = oxy;
  cv::GaussianBlur(ox2, jxx, ksize, tensor_sigma, tensor_sigma, cv::BORDER_REFLECT_101);
  cv::GaussianBlur(oy2, jyy, ksize, tensor_sigma, tensor_sigma, cv::BORDER_REFLECT_101);
  cv::GaussianBlur(oxy, jxy, ksize, tensor_sigma, tensor_sigma, cv::BORDER_REFLECT_101);
  // Normal and coherence per pixel, written over the tensor they are computed from (each
  // pixel's three values are read before its three results are written), rows in parallel.
  cv::parallel_for_(cv::Range(0, grey.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      float* pxx = jxx.ptr<float>(y);
      float* pyy = jyy.ptr<float>(y);
      float* pxy = jxy.ptr<float>(y);
      for (int x = 0; x < grey.cols; ++x) {
        const float xx = pxx[x], yy = pyy[x], xy = pxy[x];
        const float d = xx - yy;
        const float s = xx + yy;
        const float root = std::sqrt(d * d + 4 * xy * xy);
        // Dominant eigenvector (the normal) at angle theta, with (cos 2theta, sin 2theta) =
        // (d, 2 jxy) / root: half-angle formulas instead of atan2 and sincos per pixel.
        const float c2 = root > 1e-20f ? d / root : 1.0f;
        pxx[x] = std::sqrt(std::max(0.0f, 0.5f * (1 + c2)));                     // normal x
        pyy[x] = std::copysign(std::sqrt(std::max(0.0f, 0.5f * (1 - c2))), xy);  // normal y
        pxy[x] = s > 1e-12f ? root / s : 0.0f;                                   // coherence
      }
    }
  });
  m.normal_x = jxx;
  m.normal_y = jyy;
  m.coherence = jxy;
  return m;
}

double OrientationAt(const MonogenicSignal& m, int x, int y) {
  // The edge line is perpendicular to the normal: angle of (-ny, nx), wrapped into [0, pi).
  double o = std::atan2(m.normal_x.at<float>(y, x), -m.normal_y.at<float>(y, x));
  if (o < 0) o += kPi;
  if (o >= kPi) o -= kPi;
  return o;
}

double PhaseAt(const MonogenicSignal& m, const Eigen::Vector2d& p, double orientation) {
  const double e = Bilinear(m.even, p.x(), p.y());
  const double ox = Bilinear(m.odd_x, p.x(), p.y());
  const double oy = Bilinear(m.odd_y, p.x(), p.y());
  const double odd_n = -std::sin(orientation) * ox + std::cos(orientation) * oy;
  return std::atan2(odd_n, e);
}

cv::Mat ClassifyIntrinsicDimension(const MonogenicSignal& m, double i0d_amplitude,
                                   double i1d_coherence) {
  cv::Mat out(m.amplitude.size(), CV_8UC1);
  for (int y = 0; y < out.rows; ++y) {
    const float* a = m.amplitude.ptr<float>(y);
    const float* c = m.coherence.ptr<float>(y);
    std::uint8_t* o = out.ptr<std::uint8_t>(y);
    for (int x = 0; x < out.cols; ++x) {
      IntrinsicDimension d = IntrinsicDimension::kI0D;
      if (a[x] >= i0d_amplitude) {
        d = c[x] >= i1d_coherence ? IntrinsicDimension::kI1D : IntrinsicDimension::kI2D;
      }
      o[x] = static_cast<std::uint8_t>(d);
    }
  }
  return out;
}

std::vector<EdgePrimitive2D> ExtractPrimitives(const cv::Mat& bgr,
                                               const PrimitiveOptions& options) {
  if (bgr.empty()) throw InputError("image", "", "empty image");
  if (bgr.type() != CV_8UC3) throw InputError("image", "", "expected an 8-bit 3-channel image");
  options.Check();
  const double scale = options.Scale(bgr.cols);
  const double wavelength = std::max(3.0, options.wavelength * scale);
  const double spacing = std::max(1.0, options.spacing * scale);
  const double length = options.length * scale;
  const double offset = std::max(1.0, options.colour_offset * scale);
  const int border = std::max(1, static_cast<int>(std::ceil(options.border * scale)));
  const double line_fit_radius = std::max(2.0, options.line_fit_radius * scale);
  if (bgr.cols <= 2 * border + 2 || bgr.rows <= 2 * border + 2) {
    throw InputError("image", "", fmt::format("image {}x{} too small", bgr.cols, bgr.rows));
  }

  const MonogenicSignal m = ComputeMonogenic(GreyFromBgr(bgr), wavelength, options.bandwidth,
                                             std::max(0.5, options.tensor_sigma * scale));
  const float a_min = static_cast<float>(options.i0d_amplitude);
  const float i1d_coherence = static_cast<float>(options.i1d_coherence);
  const auto peak_table = PeakFitTable(wavelength, options.bandwidth);

  // Amplitude maxima across the edge (non-maximum suppression along the normal), with a
  // parabola through the log-amplitudes for the sub-pixel offset along the normal.
  std::vector<std::vector<Candidate>> per_row(bgr.rows);
  cv::parallel_for_(cv::Range(border, bgr.rows - border), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      const float* a = m.amplitude.ptr<float>(y);
      const float* gx = m.normal_x.ptr<float>(y);
      const float* gy = m.normal_y.ptr<float>(y);
      const float* coh = m.coherence.ptr<float>(y);
      for (int x = border; x < bgr.cols - border; ++x) {
        const float a0 = a[x];
        if (a0 < a_min) continue;
        const double nx = gx[x], ny = gy[x];
        const float ap = Bilinear(m.amplitude, x + nx, y + ny);
        const float am = Bilinear(m.amplitude, x - nx, y - ny);
        if (!(a0 >= ap && a0 > am)) continue;
        const double lp = std::log(std::max(ap, 1e-6f)), lm = std::log(std::max(am, 1e-6f));
        const double l0 = std::log(a0);
        const double denom = lm - 2 * l0 + lp;
        double t = denom < -1e-9 ? 0.5 * (lm - lp) / denom : 0.0;
        // Off the axes the samples at +-n are bilinear blends across the edge, which smooth
        // the profile and leave the fit nearly unbiased; within ~9 deg of an axis (minor
        // normal component below 0.15) they are not, and the correction fades in.
        const double oblique = std::min(1.0, std::min(std::abs(nx), std::abs(ny)) / 0.15);
        t = (1 - oblique) * CorrectPeakFit(*peak_table, t) + oblique * t;
        t = std::clamp(t, -0.5, 0.5);
        per_row[y].push_back(Candidate{a0, static_cast<float>(x + t * nx),
                                       static_cast<float>(y + t * ny), x, y, gx[x], gy[x],
                                       coh[x] >= i1d_coherence});
      }
    }
  });
  // Pixel -> 1 + index of its candidate in per_row (0: none), for the line fits.
  cv::Mat cand_index(bgr.size(), CV_32S, cv::Scalar(0));
  size_t total = 0;
  for (int y = 0; y < bgr.rows; ++y) {
    int* idx = cand_index.ptr<int>(y);
    for (size_t k = 0; k < per_row[y].size(); ++k) idx[per_row[y][k].px] = static_cast<int>(k) + 1;
    total += per_row[y].size();
  }
  std::vector<Candidate> candidates;
  candidates.reserve(total);
  for (auto& row : per_row) candidates.insert(candidates.end(), row.begin(), row.end());
  // Placement priority: contrast (saturating at full_confidence_amplitude, so a printed letter
  // does not outrank an object outline just by being black on white) times straightness, the
  // fraction of the pixels along the candidate's tangent within line_fit_radius that are
  // edge points of the same orientation. Long straight edges (outlines, creases) then keep
  // their samples where short strokes of print or grain cross or touch them.
  const float a_full = static_cast<float>(options.full_confidence_amplitude);
  const int reach = std::max(2, static_cast<int>(std::lround(line_fit_radius)));
  cv::parallel_for_(cv::Range(0, static_cast<int>(candidates.size())), [&](const cv::Range& r) {
    for (int k = r.start; k < r.end; ++k) {
      Candidate& c = candidates[k];
      // The edge point near a pixel: at it, or at a neighbour across the edge.
      auto same_edge_at = [&](double fx, double fy) {
        for (int across = 0; across <= 2; ++across) {
          const double o = across == 0 ? 0.0 : (across == 1 ? 1.0 : -1.0);
          const int x = RoundToInt(fx + o * c.nx);
          const int y = RoundToInt(fy + o * c.ny);
          if (x < 0 || y < 0 || x >= cand_index.cols || y >= cand_index.rows) continue;
          const int idx = cand_index.at<int>(y, x);
          if (idx == 0) continue;
          const Candidate& q = per_row[y][idx - 1];
          if (std::abs(q.nx * c.nx + q.ny * c.ny) > 0.94f) return true;  // within ~20 deg
        }
        return false;
      };
      int hits = 0;
      for (int side = -1; side <= 1; side += 2) {
        for (int step = 1; step <= reach; ++step) {
          hits += same_edge_at(c.x - side * step * c.ny, c.y + side * step * c.nx);
        }
      }
      const float straightness = hits / (2.0f * reach);
      c.priority = std::min(c.amplitude, a_full) * (0.25f + straightness) + 1e-3f * c.amplitude;
    }
  });
  // i1D points first, each group by decreasing priority: an i2D point (a corner, or an edge
  // point whose coherence noise pulled below the threshold) never blocks the edge-like
  // sampling next to it, which is what stereo matching and contours use.
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) {
                     if (a.i1d != b.i1d) return a.i1d;
                     return a.priority > b.priority;
                   });

  // Greedy by amplitude on a flat grid of cells spacing / sqrt(2) wide: a cell holds at most
  // one accepted primitive, and every one closer than `spacing` lies within two cells. The
  // spacing applies along an edge: a parallel edge farther across than `parallel_offset` (a
  // printed stripe along a box's outline, a plank gap's two sides) is a different edge and
  // keeps its own samples instead of losing them to the stronger one next to it.
  const double cell = spacing / std::sqrt(2.0);
  const int gw = static_cast<int>(std::ceil(bgr.cols / cell)) + 1;
  const int gh = static_cast<int>(std::ceil(bgr.rows / cell)) + 1;
  const float kEmpty = std::numeric_limits<float>::quiet_NaN();
  struct Taken {
    float x, y, nx, ny;  // position and unit normal (sign arbitrary)
  };
  std::vector<Taken> grid(static_cast<size_t>(gw) * gh, Taken{kEmpty, kEmpty, 0, 0});
  const float spacing2 = static_cast<float>(spacing * spacing);
  const float parallel_offset = static_cast<float>(options.parallel_offset * scale);
  const float* lut = SrgbByteToLinearTable();
  std::vector<EdgePrimitive2D> out;
  for (const Candidate& c : candidates) {
    const IntrinsicDimension kind = c.i1d ? IntrinsicDimension::kI1D : IntrinsicDimension::kI2D;
    if (kind == IntrinsicDimension::kI2D && !options.keep_i2d) continue;
    const int gx = static_cast<int>(c.x / cell), gy = static_cast<int>(c.y / cell);
    bool free = true;
    for (int cy = std::max(0, gy - 2); cy <= std::min(gh - 1, gy + 2) && free; ++cy) {
      const Taken* row = &grid[static_cast<size_t>(cy) * gw];
      for (int cx = std::max(0, gx - 2); cx <= std::min(gw - 1, gx + 2); ++cx) {
        const Taken& q = row[cx];
        const float dx = c.x - q.x, dy = c.y - q.y;
        // NaN compares false: empty cells never block.
        if (!(dx * dx + dy * dy < spacing2)) continue;
        // Parallel (within ~25 deg) and offset across: a separate edge, unless both are i2D.
        const bool parallel = std::abs(c.nx * q.nx + c.ny * q.ny) > 0.9f;
        if (c.i1d && parallel && std::abs(dx * q.nx + dy * q.ny) >= parallel_offset) continue;
        free = false;
        break;
      }
    }
    if (!free) continue;
    Taken& slot = grid[static_cast<size_t>(gy) * gw + gx];
    // A cell may already hold a parallel neighbour: keep the stronger (first) one as the
    // blocker for later candidates, the new primitive still counts as placed.
    if (std::isnan(slot.x)) slot = Taken{c.x, c.y, c.nx, c.ny};

    EdgePrimitive2D p;
    p.position = Eigen::Vector2d(c.x, c.y);
    p.orientation = OrientationAt(m, c.px, c.py);
    p.amplitude = c.amplitude;
    p.coherence = m.coherence.at<float>(c.py, c.px);
    p.kind = kind;
    p.length = length;
    const RefinedLine line =
        RefineLine(per_row, cand_index, p.position, p.orientation, line_fit_radius);
    p.orientation = line.orientation;
    p.position = line.position;
    p.phase = PhaseAt(m, p.position, p.orientation);
    p.confidence = std::min(1.0, p.amplitude / options.full_confidence_amplitude) *
                   std::clamp(p.coherence, 0.0, 1.0);
    const Eigen::Vector2d t = p.Tangent(), n = p.Normal();
    p.colour_left = SampleColour(bgr, lut, p.position - offset * n, t);
    p.colour_middle = SampleColour(bgr, lut, p.position, t);
    p.colour_right = SampleColour(bgr, lut, p.position + offset * n, t);
    out.push_back(p);
  }
  return out;
}

}  // namespace ecvgrasp
