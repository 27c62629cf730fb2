// Filming: frames at a fixed interval of simulated time, PNG sequences and movies, and no GL
// context at all when there are no views.
#include "render/filmer.hpp"
#include "movie_probe.hpp"
#include "render/gl_context.hpp"
#include "render/image.hpp"
#include "render/video.hpp"
#include "render_test_util.hpp"
#include "sim/model/params.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>

extern "C" {
#include <libavutil/pixdesc.h>
}

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <vector>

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

// Films frames first..last (interval 0.1 s) of a small top view.
void film(Filmer& f, sim::Snapshot& s, int first, int last) {
  for (int k = first; k <= last; ++k) {
    s.time = 0.1 * k;
    f.capture(s);
  }
}

// A checkpointing run writes its movie in segments and joins them at the end: every frame
// once, in one playable H.264 file, and no segments left behind.
TEST(FilmerTest, SegmentsBetweenCheckpointsJoinIntoOneMovie) {
  const fs::path d = temp_dir("segments");
  sim::Params p;
  p.output.checkpoint_interval = 0.3;
  p.output.views = {small_view("top")};
  auto s = test::random_snapshot(20, 7);
  {
    Filmer f(p, d.string());
    film(f, s, 0, 3);
    EXPECT_EQ(f.checkpoint(), (std::vector<std::int64_t>{4, 1}));
    film(f, s, 4, 8);
    EXPECT_EQ(f.checkpoint(), (std::vector<std::int64_t>{9, 2}));
    EXPECT_EQ(f.checkpoint(), (std::vector<std::int64_t>{9, 2}));  // nothing filmed: no empty segment
    film(f, s, 9, 11);
    f.finish();
  }
  const MovieInfo info = probe((d / "top.mp4").string());
  EXPECT_EQ(info.frames, 12);
  EXPECT_EQ(info.width, 64);
  EXPECT_EQ(info.codec, have_libx264() ? AV_CODEC_ID_H264 : AV_CODEC_ID_MPEG4);
  EXPECT_FALSE(fs::exists(d / "top.segments"));
  fs::remove_all(d);
}

// An interrupted run leaves its joined movie and its segments; a run killed while filming leaves
// a half-written segment (and maybe a finished one the checkpoint never saw).  resume() drops
// what came after the checkpoint, the frames are filmed again, and the movie has each once.
TEST(FilmerTest, ResumeDropsWhatCameAfterTheCheckpointAndContinues) {
  const fs::path d = temp_dir("film_resume");
  sim::Params p;
  p.output.checkpoint_interval = 0.3;
  p.output.views = {small_view("top")};
  auto s = test::random_snapshot(20, 8);
  std::vector<std::int64_t> cursor;
  {
    Filmer f(p, d.string());
    film(f, s, 0, 4);
    cursor = f.checkpoint();
    film(f, s, 5, 7);
    f.checkpoint();  // a checkpoint the (simulated) kill prevented from being written
    film(f, s, 8, 9);
    f.finish(true);  // as after SIGINT: joined movie written, segments kept
  }
  EXPECT_EQ(probe((d / "top.mp4").string()).frames, 10);
  std::ofstream(d / "top.segments" / "000002.mp4.part") << "half a segment";
  {
    Filmer f(p, d.string());
    f.resume(cursor);
    EXPECT_NEAR(f.next_time(), 0.5, 1e-12);
    EXPECT_TRUE(fs::exists(d / "top.segments" / "000000.mp4"));
    EXPECT_FALSE(fs::exists(d / "top.segments" / "000001.mp4"));
    EXPECT_FALSE(fs::exists(d / "top.segments" / "000002.mp4.part"));
    film(f, s, 5, 14);
    f.finish();
  }
  EXPECT_EQ(probe((d / "top.mp4").string()).frames, 15);
  EXPECT_FALSE(fs::exists(d / "top.segments"));
  // A cursor for other views, or a missing segment, is refused.
  {
    Filmer f(p, d.string());
    EXPECT_THROW(f.resume({1, 0, 2, 0}), std::runtime_error);
    EXPECT_THROW(f.resume({5, 1}), std::runtime_error);  // segment 000000.mp4 no longer exists
  }
  fs::remove_all(d);
}

// One decoded frame of a movie: its timestamp [us] and a hash (FNV-1a) of its pixels.
struct DecodedFrame {
  std::int64_t pts_us = 0;
  std::uint64_t hash = 0;
  bool operator==(const DecodedFrame&) const = default;
};

// Every frame of the movie's video stream, decoded, in presentation order.
std::vector<DecodedFrame> decoded_frames(const std::string& path) {
  std::vector<DecodedFrame> out;
  AVFormatContext* fmt = nullptr;
  if (avformat_open_input(&fmt, path.c_str(), nullptr, nullptr) < 0) throw std::runtime_error("cannot open " + path);
  avformat_find_stream_info(fmt, nullptr);
  const int si = av_find_best_stream(fmt, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (si < 0) {
    avformat_close_input(&fmt);
    throw std::runtime_error(path + ": no video stream");
  }
  const AVStream* st = fmt->streams[si];
  const AVCodec* codec = avcodec_find_decoder(st->codecpar->codec_id);
  AVCodecContext* ctx = avcodec_alloc_context3(codec);
  avcodec_parameters_to_context(ctx, st->codecpar);
  ctx->thread_count = 1;
  avcodec_open2(ctx, codec, nullptr);
  AVPacket* pkt = av_packet_alloc();
  AVFrame* frame = av_frame_alloc();
  auto drain = [&] {
    while (avcodec_receive_frame(ctx, frame) == 0) {
      DecodedFrame f;
      f.pts_us = av_rescale_q(frame->best_effort_timestamp, st->time_base, AVRational{1, 1000000});
      std::uint64_t h = 14695981039346656037ull;
      const AVPixFmtDescriptor* desc = av_pix_fmt_desc_get(static_cast<AVPixelFormat>(frame->format));
      for (int plane = 0; plane < 4 && frame->data[plane]; ++plane) {
        const bool chroma = plane == 1 || plane == 2;
        const int w = chroma ? AV_CEIL_RSHIFT(frame->width, desc->log2_chroma_w) : frame->width;
        const int rows = chroma ? AV_CEIL_RSHIFT(frame->height, desc->log2_chroma_h) : frame->height;
        for (int y = 0; y < rows; ++y)
          for (int x = 0; x < w; ++x) {
            h ^= frame->data[plane][static_cast<std::ptrdiff_t>(y) * frame->linesize[plane] + x];
            h *= 1099511628211ull;
          }
      }
      f.hash = h;
      out.push_back(f);
      av_frame_unref(frame);
    }
  };
  while (av_read_frame(fmt, pkt) >= 0) {
    if (pkt->stream_index == si && avcodec_send_packet(ctx, pkt) == 0) drain();
    av_packet_unref(pkt);
  }
  avcodec_send_packet(ctx, nullptr);
  drain();
  av_frame_free(&frame);
  av_packet_free(&pkt);
  avcodec_free_context(&ctx);
  avformat_close_input(&fmt);
  return out;
}

// The whole command: a filmed run killed with SIGKILL as its first checkpoint appears, and
// again as a movie segment far into the run appears, and resumed, has a movie with the frames
// of an uninterrupted run: each frame once, at its time, with its pixels.
TEST(FilmerTest, KilledFilmedRunResumesWithEveryFrameOnce) {
  const std::string bin = MAGBEADS_BINARY, scene = std::string(MAGBEADS_SOURCE_DIR) + "/tests/data/scenes/tiny.yaml";
  const std::string opts =
      " --set run.duration=1.5s --set output.checkpoint_interval=20ms --set output.snapshot_interval=0"
      " --set 'output.views=[{name: top, width: 64, height: 48, interval: 10 ms}]'";
  // The folders go however the test ends.
  struct RemoveAtEnd {
    std::vector<fs::path> dirs;
    ~RemoveAtEnd() {
      std::error_code ec;
      for (const fs::path& d : dirs) fs::remove_all(d, ec);
    }
  } cleanup;
  const fs::path ref = test::temp_dir("film_kill_ref", false);
  cleanup.dirs.push_back(ref);
  ASSERT_EQ(std::system((bin + " run " + scene + " -o " + ref.string() + opts + " > /dev/null 2>&1").c_str()), 0);
  const std::vector<DecodedFrame> want = decoded_frames((ref / "top.mp4").string());
  ASSERT_EQ(want.size(), 151u);
  // The beads move between frames: a repeated or a dropped frame changes the hashes.
  std::set<std::uint64_t> distinct;
  for (const DecodedFrame& f : want) distinct.insert(f.hash);
  EXPECT_GT(distinct.size(), want.size() / 2) << "the frames are too alike to tell a repeated one";
  // Segment k closes at the checkpoint at (k + 1) * 20 ms: 000020.mp4 at 0.42 s of 1.5 s.
  for (const char* when : {"checkpoint.bin", "top.segments/000020.mp4"}) {
    const fs::path d = test::temp_dir(std::string("film_kill_") + fs::path(when).stem().string(), false);
    cleanup.dirs.push_back(d);
    const int rc = std::system(("bash " + std::string(MAGBEADS_SOURCE_DIR) + "/tests/data/signal_after.sh KILL 0 " +
                                (d / when).string() + " " + bin + " run " + scene + " -o " + d.string() + opts +
                                " > /dev/null 2>&1")
                                   .c_str());
    ASSERT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 128 + 9) << "not killed when " << when << " appeared";
    ASSERT_TRUE(fs::exists(d / "checkpoint.bin")) << "killed when " << when << " appeared";
    ASSERT_EQ(std::system((bin + " run " + scene + " -o " + d.string() + opts + " --resume > /dev/null 2>&1").c_str()),
              0);
    const std::vector<DecodedFrame> got = decoded_frames((d / "top.mp4").string());
    ASSERT_EQ(got.size(), want.size()) << "killed when " << when << " appeared";
    for (std::size_t k = 0; k < want.size(); ++k) {
      EXPECT_EQ(got[k].pts_us, want[k].pts_us) << "frame " << k << ", killed when " << when << " appeared";
      EXPECT_EQ(got[k].hash, want[k].hash) << "frame " << k << ", killed when " << when << " appeared";
    }
    EXPECT_FALSE(fs::exists(d / "top.segments"));
  }
}

}  // namespace
}  // namespace magbeads::render
