// RGBA8 images (rows top to bottom), PNG files, and the image comparison of the golden tests.
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace magbeads::render {

/// An 8-bit RGBA image, rows stored top to bottom, 4 bytes per pixel, no padding.
struct Image {
  int width = 0;                   ///< [px]
  int height = 0;                  ///< [px]
  std::vector<std::uint8_t> rgba;  ///< width * height * 4 bytes

  Image() = default;
  /// A w x h image filled with one colour.
  Image(int w, int h, std::array<std::uint8_t, 4> fill = {0, 0, 0, 255});
  /// Pointer to pixel (x, y), y counted from the top.
  std::uint8_t* at(int x, int y) { return rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4; }
  const std::uint8_t* at(int x, int y) const { return rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4; }
  /// Copies src into this image with its top-left corner at (x, y), clipped.
  void blit(const Image& src, int x, int y);
};

/// Error reading or writing an image file; what() names the file.
struct ImageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Writes img as an 8-bit PNG, RGB (alpha dropped) or RGBA, to a temporary name beside path and
/// renames it, so no reader sees half a file.  compression: zlib level 0-9 (default 3: fast).
void write_png(const std::string& path, const Image& img, bool keep_alpha = false, int compression = 3);
/// Encodes img as PNG into memory (for timing and tests).
std::vector<std::uint8_t> encode_png(const Image& img, bool keep_alpha = false, int compression = 3);
/// Reads a PNG of any colour type as RGBA8.
Image read_png(const std::string& path);

/// How two images differ: the foreground coverage of each (fraction of pixels that differ from
/// the background by more than 24 in some channel), and the mean squared difference per
/// channel (0..255 scale) over all pixels.
struct ImageDiff {
  double coverage_a = 0.0;  ///< foreground fraction of a
  double coverage_b = 0.0;  ///< foreground fraction of b
  double mse = 0.0;         ///< mean of (a - b)^2 over all RGB channels
};
/// Compares two images of equal size (throws std::invalid_argument otherwise).
ImageDiff compare_images(const Image& a, const Image& b, std::array<std::uint8_t, 3> background);

}  // namespace magbeads::render
