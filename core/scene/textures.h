// SPDX-License-Identifier: MIT
// Procedural textures (label, wood, noise, plain) and image textures, baked into linear-RGB
// CV_32FC3 images (RGB channel order, row 0 = top, as Material::texture expects). Patterns are
// defined in metres, so the look does not depend on the texel density; everything random comes
// from a std::mt19937 seeded with the spec's seed, so the same spec gives the same texels.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace ecvgrasp {

struct TextureSpec {
  enum class Kind { kPlain, kLabel, kWood, kNoise, kImage };
  Kind kind = Kind::kPlain;
  int seed = 0;
  // Linear RGB. plain: the colour; label: the base (paper) colour; wood: the light wood;
  // noise: the mean colour.
  Eigen::Vector3f colour{0.6f, 0.6f, 0.6f};
  std::vector<Eigen::Vector3f> accents;         // label: colours of blocks and stripes
  Eigen::Vector3f ink{0.012f, 0.012f, 0.015f};  // label: text-like marks on light ground
  Eigen::Vector3f dark{0.16f, 0.07f, 0.025f};   // wood: the dark rings and grain
  double amplitude = 0.25;                      // noise: relative brightness variation, [0,1]
  double feature_size = 0.004;                  // m, noise: size of the coarsest octave's cells
  int octaves = 4;                       // noise: number of octaves, each half the size of the last
  double ring_spacing = 0.008;           // m, wood: distance between growth rings
  double plank_width = 0.0;              // m, wood: board width across the grain, 0 = one board
  std::shared_ptr<const cv::Mat> image;  // image: the texture itself (linear RGB CV_32FC3)
};

const char* TextureKindName(TextureSpec::Kind kind);
// Field-wise equality (images compare by identity: the same loaded file).
bool operator==(const TextureSpec& a, const TextureSpec& b);
inline bool operator!=(const TextureSpec& a, const TextureSpec& b) { return !(a == b); }
// e.g. "label(seed=11, colour=(0.89,0.86,0.79), accents=3)".
std::ostream& operator<<(std::ostream& os, const TextureSpec& spec);

// Texture size in texels for a surface of `size_m` (u, v extents in metres): the given density,
// at least 2 texels, the longer side capped at `max_side` keeping the aspect ratio.
cv::Size TextureSizeFor(const Eigen::Vector2d& size_m, double texels_per_metre, int max_side);

// Bakes a procedural texture for a surface of `size_m` metres. For kImage returns the image.
cv::Mat BakeTexture(const TextureSpec& spec, const Eigen::Vector2d& size_m, double texels_per_metre,
                    int max_side = 2048);

// 8-bit sRGB BGR(A) image to linear RGB CV_32FC3.
cv::Mat LinearRgbFromBgr8(const cv::Mat& bgr);

// Reads an image file (PNG, JPEG, BMP, TIFF or PNM; core/io/image_io.h) as a linear-RGB
// texture; throws InputError(where, field, ...) naming `file` when it is missing, empty, corrupt
// or too large. When `texels_left` is given, the image's pixels are taken from it before
// anything is decoded, and an image that does not fit is an InputError.
cv::Mat ReadTextureImage(const std::filesystem::path& file, const std::string& where,
                         const std::string& field, long long* texels_left = nullptr);
// The same for image file bytes held in memory (textures embedded in glTF), `name` for messages.
cv::Mat DecodeTextureImage(const std::string& bytes, const std::string& where,
                           const std::string& field, const std::string& name,
                           long long* texels_left = nullptr);

}  // namespace ecvgrasp
