// PNG writing and reading, image comparison.
#include "render/image.hpp"
#include "render_test_util.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace magbeads::render {
namespace {

namespace fs = std::filesystem;

using test::temp_dir;

Image gradient(int w, int h) {
  Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = img.at(x, y);
      p[0] = static_cast<std::uint8_t>(x * 255 / (w - 1));
      p[1] = static_cast<std::uint8_t>(y * 255 / (h - 1));
      p[2] = 77;
      p[3] = static_cast<std::uint8_t>((x + y) % 256);
    }
  return img;
}

TEST(ImageTest, PngRoundTripRgbAndRgba) {
  const fs::path d = temp_dir("png");
  const Image img = gradient(37, 21);
  write_png((d / "rgb.png").string(), img);
  write_png((d / "rgba.png").string(), img, true, 9);
  const Image rgb = read_png((d / "rgb.png").string());
  const Image rgba = read_png((d / "rgba.png").string());
  ASSERT_EQ(rgb.width, 37);
  ASSERT_EQ(rgb.height, 21);
  for (std::size_t i = 0; i < img.rgba.size(); ++i) {
    EXPECT_EQ(rgba.rgba[i], img.rgba[i]);
    EXPECT_EQ(rgb.rgba[i], i % 4 == 3 ? 255 : img.rgba[i]);
  }
  // Top row first: pixel (0, 0) has green 0, the bottom row green 255.
  EXPECT_EQ(rgb.at(0, 0)[1], 0);
  EXPECT_EQ(rgb.at(0, 20)[1], 255);
  // Written through a temporary name: nothing else is left in the directory.
  int files = 0;
  for (const auto& e : fs::directory_iterator(d)) files += e.is_regular_file();
  EXPECT_EQ(files, 2);
  fs::remove_all(d);
}

TEST(ImageTest, ReadingAMissingFileNamesIt) {
  try {
    read_png("/nonexistent/dir/x.png");
    FAIL();
  } catch (const ImageError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/x.png"), std::string::npos);
  }
  EXPECT_THROW(write_png("/nonexistent/dir/x.png", gradient(4, 4)), ImageError);
}

TEST(ImageTest, CompareMeasuresCoverageAndMse) {
  Image a(10, 10, {255, 255, 255, 255});
  Image b = a;
  for (int x = 0; x < 10; ++x) b.at(x, 0)[0] = 0;  // one red-less row: 10 % coverage
  const ImageDiff d = compare_images(a, b, {255, 255, 255});
  EXPECT_DOUBLE_EQ(d.coverage_a, 0.0);
  EXPECT_DOUBLE_EQ(d.coverage_b, 0.1);
  EXPECT_NEAR(d.mse, 255.0 * 255.0 * 10 / 300.0, 1e-9);
  EXPECT_THROW(compare_images(a, Image(5, 5), {0, 0, 0}), std::invalid_argument);
}

TEST(ImageTest, BlitClips) {
  Image dst(4, 4, {0, 0, 0, 255});
  dst.blit(Image(3, 3, {9, 9, 9, 255}), 2, -1);
  EXPECT_EQ(dst.at(2, 0)[0], 9);
  EXPECT_EQ(dst.at(3, 1)[0], 9);
  EXPECT_EQ(dst.at(2, 2)[0], 0);
  EXPECT_EQ(dst.at(1, 0)[0], 0);
}

}  // namespace
}  // namespace magbeads::render
