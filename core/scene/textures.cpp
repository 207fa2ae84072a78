// SPDX-License-Identifier: MIT
#include "core/scene/textures.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bitset>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "core/common/errors.h"
#include "core/common/units.h"
#include "core/geometry/colour.h"
#include "core/io/image_io.h"
#include "core/io/read_file.h"

namespace ecvgrasp {
namespace {

cv::Scalar ToScalar(const Eigen::Vector3f& rgb) { return {rgb.x(), rgb.y(), rgb.z()}; }

float Luminance(const cv::Vec3f& rgb) {
  return 0.2126f * rgb[0] + 0.7152f * rgb[1] + 0.0722f * rgb[2];
}

double Uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
int UniformInt(std::mt19937& rng, int lo, int hi) {
  return std::uniform_int_distribution<int>(lo, hi)(rng);
}

// Uniform value in [0, 1) from a seed and a texel position (integer hash, lowbias32 mix), for
// per-texel noise that parallel loops can evaluate in any order.
float HashUnit(uint32_t seed, int r, int c) {
  uint32_t h =
      seed ^ (static_cast<uint32_t>(r) * 0x9E3779B1u) ^ (static_cast<uint32_t>(c) * 0x85EBCA77u);
  h ^= h >> 16;
  h *= 0x7FEB352Du;
  h ^= h >> 15;
  h *= 0x846CA68Bu;
  h ^= h >> 16;
  return static_cast<float>(h >> 8) * (1.0f / 16777216.0f);
}

// Value noise in [-1, 1] (roughly) with lattice cells of cell_x x cell_y texels: random lattice
// values interpolated bicubically (smooth, for noise that bends other patterns) or bilinearly
// (cheaper, where the noise is seen directly). Anisotropic cells give grain-like streaks.
cv::Mat ValueNoise(cv::Size size, double cell_x, double cell_y, std::mt19937& rng,
                   int interpolation = cv::INTER_CUBIC) {
  // A cell larger than the texture looks the same as one as large as the texture (a smooth
  // ramp), but the upsampled lattice below would grow with it: capped at the texture's side it
  // stays within 4 x 4 times the texture's area.
  cell_x = std::clamp(cell_x, 1.0, std::max(1.0, static_cast<double>(size.width)));
  cell_y = std::clamp(cell_y, 1.0, std::max(1.0, static_cast<double>(size.height)));
  const int gw = static_cast<int>(std::ceil(size.width / cell_x)) + 3;
  const int gh = static_cast<int>(std::ceil(size.height / cell_y)) + 3;
  cv::Mat lattice(gh, gw, CV_32F);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int r = 0; r < gh; ++r) {
    float* row = lattice.ptr<float>(r);
    for (int c = 0; c < gw; ++c) row[c] = u(rng);
  }
  cv::Mat big;
  cv::resize(lattice, big,
             cv::Size(static_cast<int>(std::lround(gw * cell_x)),
                      static_cast<int>(std::lround(gh * cell_y))),
             0, 0, interpolation);
  // Skip the first cell, where the bicubic interpolation sees the lattice's border.
  const int ox = static_cast<int>(cell_x), oy = static_cast<int>(cell_y);
  return big(cv::Rect(ox, oy, size.width, size.height));
}

cv::Rect TexelRect(double x0, double y0, double x1, double y1) {
  const int ix0 = static_cast<int>(std::lround(x0)), iy0 = static_cast<int>(std::lround(y0));
  const int ix1 = std::max(ix0 + 1, static_cast<int>(std::lround(x1)));
  const int iy1 = std::max(iy0 + 1, static_cast<int>(std::lround(y1)));
  return {cv::Point(ix0, iy0), cv::Point(ix1, iy1)};
}

// Printed packaging: colour blocks, stripes, and rows of text-like glyphs (3x5 cell bitmaps,
// ~0.6 mm strokes at typical font sizes), with a faint print grain. Glyph colour follows the
// local ground (dark ink on light, light ink on dark) as on real labels.
cv::Mat BakeLabel(const TextureSpec& spec, cv::Size size, double tpm) {
  std::mt19937 rng(static_cast<std::mt19937::result_type>(spec.seed));
  const int w = size.width, h = size.height;
  cv::Mat img(size, CV_32FC3, ToScalar(spec.colour));
  std::vector<Eigen::Vector3f> accents = spec.accents;
  if (accents.empty()) accents.push_back(spec.ink);
  auto accent = [&]() {
    return ToScalar(accents[UniformInt(rng, 0, static_cast<int>(accents.size()) - 1)]);
  };

  const int blocks = UniformInt(rng, 2, 5);
  for (int i = 0; i < blocks; ++i) {
    const double bw = Uniform(rng, 0.25, 0.7) * w, bh = Uniform(rng, 0.1, 0.35) * h;
    const double x0 = Uniform(rng, -0.15, 1.0) * w - bw / 3,
                 y0 = Uniform(rng, -0.1, 1.0) * h - bh / 3;
    cv::rectangle(img, TexelRect(x0, y0, x0 + bw, y0 + bh), accent(), cv::FILLED);
  }
  const int stripes = UniformInt(rng, 1, 3);
  for (int i = 0; i < stripes; ++i) {
    const double t = Uniform(rng, 0.002, 0.008) * tpm, y0 = Uniform(rng, 0.0, 1.0) * h;
    cv::rectangle(img, TexelRect(0, y0, w, y0 + t), i == 0 ? accent() : ToScalar(spec.ink),
                  cv::FILLED);
  }

  const cv::Scalar light_ink(0.85, 0.85, 0.82);
  const double fonts_mm[] = {2.5, 3.0, 3.0, 3.5, 4.0, 4.0, 5.0, 7.0, 10.0};
  const double margin = Uniform(rng, 0.002, 0.005) * tpm;
  double y = margin;
  while (y < h) {
    const double font = fonts_mm[UniformInt(rng, 0, 8)] * 1e-3 * tpm;  // glyph height, texels
    if (Uniform(rng, 0, 1) < 0.08) {                                   // blank line
      y += font * 1.45;
      continue;
    }
    // Glyphs under 2 texels high are a blur at this density; on a large part (several metres)
    // drawing them would take millions of sub-texel rectangles per row.
    if (font < 2.0) {
      y += font * 1.45;
      continue;
    }
    const double glyph_w = 0.62 * font, gap = 0.16 * font, word_gap = 0.6 * font;
    const double cw = glyph_w / 3, ch = font / 5;
    double x = margin + Uniform(rng, 0.0, 0.15) * w;
    const double row_end = Uniform(rng, 0.7, 1.0) * w - margin;
    while (x + glyph_w < row_end) {
      const int letters = UniformInt(rng, 2, 8);
      const int sx = std::clamp(static_cast<int>(x + letters * glyph_w / 2), 0, w - 1);
      const int sy = std::clamp(static_cast<int>(y + font / 2), 0, h - 1);
      const cv::Scalar colour =
          Luminance(img.at<cv::Vec3f>(sy, sx)) > 0.18f ? ToScalar(spec.ink) : light_ink;
      for (int g = 0; g < letters && x + glyph_w < row_end; ++g) {
        unsigned bits = static_cast<unsigned>(rng()) & 0x7fffu;  // 3 columns x 5 rows
        if (std::bitset<15>(bits).count() < 5) bits |= 0x4925u;  // a vertical stroke pair
        for (int cell = 0; cell < 15; ++cell) {
          if (!(bits & (1u << cell))) continue;
          const double cx = x + (cell % 3) * cw, cy = y + (cell / 3) * ch;
          cv::rectangle(img, TexelRect(cx, cy, cx + cw, cy + ch), colour, cv::FILLED);
        }
        x += glyph_w + gap;
      }
      x += word_gap;
    }
    y += font * 1.45;
  }

  // Print grain (+-6% per texel) over a halftone-like mottle (2 mm cells, +-12%), so that
  // even the blank parts of the label carry some texture, as printed board does.
  const cv::Mat mottle = ValueNoise(size, 0.002 * tpm, 0.002 * tpm, rng, cv::INTER_LINEAR);
  std::uniform_real_distribution<float> grain(0.94f, 1.06f);
  for (int r = 0; r < h; ++r) {
    cv::Vec3f* row = img.ptr<cv::Vec3f>(r);
    const float* m = mottle.ptr<float>(r);
    for (int c = 0; c < w; ++c) row[c] *= grain(rng) * (1.0f + 0.12f * m[c]);
  }
  return img;
}

// Wood: growth rings across the grain (v), warped by low-frequency noise, long grain streaks
// along u, and optionally boards with dark seams.
cv::Mat BakeWood(const TextureSpec& spec, cv::Size size, double tpm) {
  std::mt19937 rng(static_cast<std::mt19937::result_type>(spec.seed));
  // Ring distortion: long, slow waves along the grain plus a little local wobble.
  const cv::Mat warp = ValueNoise(size, 0.25 * tpm, 0.05 * tpm, rng);
  const cv::Mat fine_warp = ValueNoise(size, 0.02 * tpm, 0.006 * tpm, rng);
  const cv::Mat grain = ValueNoise(size, 0.03 * tpm, 0.0006 * tpm, rng, cv::INTER_LINEAR);
  const uint32_t speckle_seed = static_cast<uint32_t>(rng());
  const float ring_px = static_cast<float>(std::max(spec.ring_spacing * tpm, 2.0));
  const double plank_px = spec.plank_width * tpm;
  const double seam_px = std::max(1.0, 0.0015 * tpm);
  std::vector<float> board_phase(1, 0.0f), board_tone(1, 1.0f);
  if (plank_px > 0) {
    const int boards = static_cast<int>(size.height / plank_px) + 2;
    board_phase.resize(boards);
    board_tone.resize(boards);
    for (int b = 0; b < boards; ++b) {
      board_phase[b] = static_cast<float>(Uniform(rng, 0, 1));
      board_tone[b] = static_cast<float>(Uniform(rng, 0.85, 1.1));
    }
  }
  cv::Mat img(size, CV_32FC3);
  const cv::Vec3f light(spec.colour.x(), spec.colour.y(), spec.colour.z());
  const cv::Vec3f dark(spec.dark.x(), spec.dark.y(), spec.dark.z());
  // Ring profile (0.5 + 0.5 sin)^3 over one period, tabulated: the loop runs per texel.
  constexpr int kTable = 1024;
  std::array<float, kTable + 1> ring_table;
  for (int i = 0; i <= kTable; ++i) {
    const double s = 0.5 + 0.5 * std::sin(2 * kPi * i / kTable);
    ring_table[i] = static_cast<float>(s * s * s);
  }
  // Rows are independent: bake them in parallel (deterministic, each row is a pure function).
  cv::parallel_for_(cv::Range(0, size.height), [&](const cv::Range& rows) {
    for (int r = rows.start; r < rows.end; ++r) {
      const float* wp = warp.ptr<float>(r);
      const float* fw = fine_warp.ptr<float>(r);
      const float* gr = grain.ptr<float>(r);
      cv::Vec3f* out = img.ptr<cv::Vec3f>(r);
      const int board = plank_px > 0 ? static_cast<int>(r / plank_px) : 0;
      const bool seam = plank_px > 0 && (r - board * plank_px < seam_px);
      const float tone = board_tone[board];
      const float row_phase = static_cast<float>(r) / ring_px + board_phase[board];
      for (int c = 0; c < size.width; ++c) {
        if (seam) {
          out[c] = dark * 0.4f;
          continue;
        }
        const float phase = row_phase + 1.5f * wp[c] + 0.3f * fw[c];
        const float frac = phase - std::floor(phase);
        const float ring = ring_table[static_cast<int>(frac * kTable)];  // narrow dark bands
        const float speckle = HashUnit(speckle_seed, r, c);              // pores, per texel
        const float t = std::clamp(0.5f * ring + 0.125f * (1 + gr[c]) + 0.1f * speckle, 0.0f, 1.0f);
        const cv::Vec3f colour = (light * (1 - t) + dark * t) * tone;
        out[c] = cv::Vec3f(std::min(colour[0], 1.0f), std::min(colour[1], 1.0f),
                           std::min(colour[2], 1.0f));
      }
    }
  });
  return img;
}

// Multi-octave value noise around a mean colour.
cv::Mat BakeNoise(const TextureSpec& spec, cv::Size size, double tpm) {
  std::mt19937 rng(static_cast<std::mt19937::result_type>(spec.seed));
  cv::Mat sum(size, CV_32F, cv::Scalar(0));
  double cell = spec.feature_size * tpm, weight = 1.0, total = 0.0;
  for (int o = 0; o < spec.octaves; ++o) {
    sum += ValueNoise(size, cell, cell, rng) * weight;
    total += weight;
    cell /= 2;
    weight *= 0.6;
  }
  sum *= spec.amplitude / total;
  cv::Mat img(size, CV_32FC3);
  const cv::Vec3f mean(spec.colour.x(), spec.colour.y(), spec.colour.z());
  for (int r = 0; r < size.height; ++r) {
    const float* s = sum.ptr<float>(r);
    cv::Vec3f* out = img.ptr<cv::Vec3f>(r);
    for (int c = 0; c < size.width; ++c) out[c] = mean * (1.0f + s[c]);
  }
  return img;
}

}  // namespace

const char* TextureKindName(TextureSpec::Kind kind) {
  switch (kind) {
    case TextureSpec::Kind::kPlain:
      return "plain";
    case TextureSpec::Kind::kLabel:
      return "label";
    case TextureSpec::Kind::kWood:
      return "wood";
    case TextureSpec::Kind::kNoise:
      return "noise";
    case TextureSpec::Kind::kImage:
      return "image";
  }
  return "?";
}

bool operator==(const TextureSpec& a, const TextureSpec& b) {
  return a.kind == b.kind && a.seed == b.seed && a.colour == b.colour && a.accents == b.accents &&
         a.ink == b.ink && a.dark == b.dark && a.amplitude == b.amplitude &&
         a.feature_size == b.feature_size && a.octaves == b.octaves &&
         a.ring_spacing == b.ring_spacing && a.plank_width == b.plank_width && a.image == b.image;
}

std::ostream& operator<<(std::ostream& os, const TextureSpec& spec) {
  os << TextureKindName(spec.kind) << "(";
  if (spec.kind == TextureSpec::Kind::kImage) {
    return os << (spec.image ? fmt::format("{}x{}", spec.image->cols, spec.image->rows) : "none")
              << ")";
  }
  if (spec.kind != TextureSpec::Kind::kPlain) os << "seed=" << spec.seed << ", ";
  os << fmt::format("colour=({:.3g},{:.3g},{:.3g})", spec.colour.x(), spec.colour.y(),
                    spec.colour.z());
  switch (spec.kind) {
    case TextureSpec::Kind::kLabel:
      os << ", accents=" << spec.accents.size();
      break;
    case TextureSpec::Kind::kWood:
      os << ", ring_spacing=" << spec.ring_spacing << ", plank_width=" << spec.plank_width;
      break;
    case TextureSpec::Kind::kNoise:
      os << ", amplitude=" << spec.amplitude << ", feature_size=" << spec.feature_size
         << ", octaves=" << spec.octaves;
      break;
    default:
      break;
  }
  return os << ")";
}

cv::Size TextureSizeFor(const Eigen::Vector2d& size_m, double texels_per_metre, int max_side) {
  double w = size_m.x() * texels_per_metre, h = size_m.y() * texels_per_metre;
  const double longer = std::max(w, h);
  if (longer > max_side) {
    w *= max_side / longer;
    h *= max_side / longer;
  }
  return {std::max(2, static_cast<int>(std::lround(w))),
          std::max(2, static_cast<int>(std::lround(h)))};
}

cv::Mat BakeTexture(const TextureSpec& spec, const Eigen::Vector2d& size_m, double texels_per_metre,
                    int max_side) {
  if (spec.kind == TextureSpec::Kind::kImage) return spec.image ? *spec.image : cv::Mat();
  const cv::Size size = TextureSizeFor(size_m, texels_per_metre, max_side);
  // Effective density after capping (the same along u and v up to rounding).
  const double tpm = size.width / std::max(size_m.x(), 1e-9);
  cv::Mat img;
  switch (spec.kind) {
    case TextureSpec::Kind::kPlain:
      img = cv::Mat(size, CV_32FC3, ToScalar(spec.colour));
      break;
    case TextureSpec::Kind::kLabel:
      img = BakeLabel(spec, size, tpm);
      break;
    case TextureSpec::Kind::kWood:
      img = BakeWood(spec, size, tpm);
      break;
    case TextureSpec::Kind::kNoise:
      img = BakeNoise(spec, size, tpm);
      break;
    case TextureSpec::Kind::kImage:
      break;
  }
  cv::min(cv::max(img, 0.0), 1.0, img);
  return img;
}

cv::Mat LinearRgbFromBgr8(const cv::Mat& bgr) {
  const float* lut = SrgbByteToLinearTable();
  cv::Mat out(bgr.size(), CV_32FC3);
  const int channels = bgr.channels();
  for (int r = 0; r < bgr.rows; ++r) {
    const uint8_t* in = bgr.ptr<uint8_t>(r);
    cv::Vec3f* o = out.ptr<cv::Vec3f>(r);
    for (int c = 0; c < bgr.cols; ++c) {
      const uint8_t* px = in + c * channels;
      if (channels >= 3) {
        o[c] = cv::Vec3f(lut[px[2]], lut[px[1]], lut[px[0]]);
      } else {
        o[c] = cv::Vec3f(lut[px[0]], lut[px[0]], lut[px[0]]);
      }
    }
  }
  return out;
}

cv::Mat ReadTextureImage(const std::filesystem::path& file, const std::string& where,
                         const std::string& field, long long* texels_left) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw InputError(where, field, fmt::format("image file '{}' not found", file.string()));
  }
  const std::string bytes = ReadFileBytes(file, kMaxImageFileBytes, where, field);
  return DecodeTextureImage(bytes, where, field, file.string(), texels_left);
}

cv::Mat DecodeTextureImage(const std::string& bytes, const std::string& where,
                           const std::string& field, const std::string& name,
                           long long* texels_left) {
  const ImageHeader header = ReadImageHeader(bytes, where, field, name);
  const long long pixels = static_cast<long long>(header.width) * header.height;
  if (texels_left != nullptr) {
    if (pixels > *texels_left) {
      throw InputError(where, field,
                       fmt::format("image '{}' ({} x {} px) does not fit in what is left of the "
                                   "scene's texture budget ({} texels)",
                                   name, header.width, header.height, std::max(0LL, *texels_left)));
    }
    *texels_left -= pixels;
  }
  return LinearRgbFromBgr8(DecodeImage(bytes, cv::IMREAD_COLOR, where, field, name));
}

}  // namespace ecvgrasp
