// Filming: frames at a fixed interval of simulated time, PNG sequences and movies, and no GL
// context at all when there are no views.
#include "render/filmer.hpp"
#include "render/gl_context.hpp"
#include "render/image.hpp"
#include "render_test_util.hpp"
#include "sim/params.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

namespace magbeads::render {
namespace {

namespace fs = std::filesystem;

// Filmer creates its output folder itself (and none without views): start from nothing.
fs::path temp_dir(const std::string& name) { return test::temp_dir(name, false); }

sim::ViewSpec small_view(const std::string& name) {
  sim::ViewSpec v;
  v.name = name;
  v.width = 64;
  v.height = 48;
  v.interval = 0.1;
  v.antialias = 1;
  return v;
}

TEST(FilmerTest, NoViewsMeansNoGlContext) {
  const long before = GlContext::contexts_created();
  sim::Params p;
  Filmer f(p, temp_dir("noviews").string());
  EXPECT_TRUE(std::isinf(f.next_time()));
  f.capture(test::snapshot({}));
  f.finish();
  EXPECT_EQ(GlContext::contexts_created(), before);
  EXPECT_FALSE(fs::exists(temp_dir("noviews")));
}

TEST(FilmerTest, PngSequenceHasOneFramePerIntervalWithNumberedNames) {
  const fs::path d = temp_dir("pngseq");
  sim::Params p;
  sim::ViewSpec v = small_view("top");
  v.png = true;
  v.mp4 = false;
  p.output.views = {v};
  {
    Filmer f(p, d.string());
    EXPECT_DOUBLE_EQ(f.next_time(), 0.0);
    auto s = test::random_snapshot(20, 5);
    // A simulation stepping at 0.01 s, calling capture when a frame is due.
    for (int step = 0; step <= 50; ++step) {
      s.time = step * 0.01;
      if (s.time + 1e-12 >= f.next_time()) f.capture(s);
    }
    EXPECT_NEAR(f.next_time(), 0.6, 1e-12);
    EXPECT_EQ(f.frames(0), 6);
  }
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(d / "top")) names.insert(e.path().filename().string());
  const std::set<std::string> want = {"frame_000000.png", "frame_000001.png", "frame_000002.png",
                                      "frame_000003.png", "frame_000004.png", "frame_000005.png"};
  EXPECT_EQ(names, want);
  const Image img = read_png((d / "top" / "frame_000003.png").string());
  EXPECT_EQ(img.width, 64);
  EXPECT_EQ(img.height, 48);
  fs::remove_all(d);
}

TEST(FilmerTest, LateSnapshotsFillEveryFrameTimeSoMovieTimeFollowsSimulatedTime) {
  const fs::path d = temp_dir("late");
  sim::Params p;
  sim::ViewSpec top = small_view("top");
  top.png = true;
  top.mp4 = true;
  sim::ViewSpec side = small_view("side");
  side.view = sim::ViewSpec::Projection::side;
  side.interval = 0.25;
  p.output.views = {top, side};
  Filmer f(p, d.string());
  auto s = test::random_snapshot(20, 6);
  s.time = 0.0;
  f.capture(s);
  s.time = 0.35;  // frames 1, 2, 3 of "top" (0.1, 0.2, 0.3) and frame 1 of "side" (0.25)
  f.capture(s);
  EXPECT_EQ(f.frames(0), 4);
  EXPECT_EQ(f.frames(1), 2);
  EXPECT_NEAR(f.next_time(), 0.4, 1e-12);
  f.finish();
  EXPECT_TRUE(fs::exists(d / "top.mp4"));
  EXPECT_TRUE(fs::exists(d / "side.mp4"));
  EXPECT_TRUE(fs::exists(d / "top" / "frame_000003.png"));
  fs::remove_all(d);
}

TEST(FilmerTest, BadViewsAreRefusedUpFront) {
  sim::Params p;
  sim::ViewSpec v = small_view("odd");
  v.width = 63;
  p.output.views = {v};
  try {
    Filmer f(p, temp_dir("bad").string());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("odd"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("even"), std::string::npos);
  }
}

}  // namespace
}  // namespace magbeads::render
