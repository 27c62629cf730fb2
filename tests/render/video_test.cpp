// MP4 output reopened with libavformat: frame count, size, codec; odd sizes refused; the
// destructor finalises a movie abandoned by an exception.
#include "render/video.hpp"
#include "movie_probe.hpp"
#include "render_test_util.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

namespace magbeads::render {
namespace {

namespace fs = std::filesystem;

Image frame_image(int w, int h, int k) {
  Image img(w, h, {255, 255, 255, 255});
  for (int y = 10; y < 30; ++y)
    for (int x = 0; x < 20; ++x) {
      std::uint8_t* p = img.at((x + 5 * k) % w, y);
      p[0] = 200;
      p[1] = 30;
      p[2] = 30;
    }
  return img;
}

using test::temp_dir;

TEST(VideoTest, H264MovieHasNFramesOfTheRightSize) {
  ASSERT_TRUE(have_libx264()) << "this libavcodec has no libx264";
  const fs::path d = temp_dir("video");
  const std::string path = (d / "movie.mp4").string();
  VideoWriter w;
  w.open(path, 160, 120, 30.0, 23);
  EXPECT_EQ(w.codec(), "libx264");
  for (int k = 0; k < 17; ++k) w.add_frame(frame_image(160, 120, k));
  EXPECT_FALSE(fs::exists(path));  // still under its temporary name
  w.close();
  ASSERT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".part"));
  const MovieInfo info = probe(path);
  EXPECT_EQ(info.frames, 17);
  EXPECT_EQ(info.width, 160);
  EXPECT_EQ(info.height, 120);
  EXPECT_EQ(info.codec, AV_CODEC_ID_H264);
  fs::remove_all(d);
}

TEST(VideoTest, Mpeg4FallbackEncoderWorks) {
  const fs::path d = temp_dir("mpeg4");
  const std::string path = (d / "movie.mp4").string();
  {
    VideoWriter w;
    w.set_codec("mpeg4");
    w.open(path, 64, 48, 25.0, 23);
    for (int k = 0; k < 5; ++k) w.add_frame(frame_image(64, 48, k));
  }
  const MovieInfo info = probe(path);
  EXPECT_EQ(info.frames, 5);
  EXPECT_EQ(info.codec, AV_CODEC_ID_MPEG4);
  fs::remove_all(d);
}

TEST(VideoTest, OddSizesAreRefused) {
  VideoWriter w;
  try {
    w.open((fs::temp_directory_path() / "odd.mp4").string(), 161, 120, 30.0, 23);
    FAIL();
  } catch (const VideoError& e) {
    EXPECT_NE(std::string(e.what()).find("even"), std::string::npos);
  }
  EXPECT_FALSE(w.is_open());
}

TEST(VideoTest, FrameSizeMismatchIsAnError) {
  const fs::path d = temp_dir("mismatch");
  VideoWriter w;
  w.open((d / "m.mp4").string(), 64, 48, 30.0, 23);
  EXPECT_THROW(w.add_frame(Image(32, 32)), VideoError);
  w.close();
  fs::remove_all(d);
}

TEST(VideoTest, DestructorFinalisesTheMovieWhenARunStopsOnAnException) {
  const fs::path d = temp_dir("abort");
  const std::string path = (d / "run.mp4").string();
  try {
    VideoWriter w;
    w.open(path, 96, 64, 30.0, 23);
    for (int k = 0; k < 9; ++k) w.add_frame(frame_image(96, 64, k));
    throw std::runtime_error("simulation blew up");
  } catch (const std::runtime_error&) {}
  const MovieInfo info = probe(path);
  EXPECT_EQ(info.frames, 9);
  EXPECT_EQ(info.width, 96);
  fs::remove_all(d);
}

}  // namespace
}  // namespace magbeads::render
