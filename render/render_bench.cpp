// render_bench: milliseconds per frame for drawing (GL + read-back), PNG encoding and H.264
// encoding, for 2291 random beads in a 60 mm x 60 mm cell (the paper's N, phi = 0.5).
//
//   render_bench [--frames N] [--beads 2291] [--width W] [--height H] [--samples S] [--backend osmesa|egl]
//                [--preset veryfast] [--png-level 3] [--encoder-threads 0] [--tune zerolatency]
//
// Besides wall time it prints the CPU time of the process per frame (every thread: llvmpipe's,
// the encoder's), which is what a frame takes from a simulation running beside it.
//
// Not a test: timings depend on the machine.  Set LP_NUM_THREADS to change llvmpipe's threads.
#include "render/frame.hpp"
#include "render/image.hpp"
#include "render/renderer.hpp"
#include "render/video.hpp"
#include "sim/io/snapshot.hpp"
#include "sim/model/params.hpp"

#include <time.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

using namespace magbeads;

namespace {

// CPU time of the whole process (all its threads) [ms].
double cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

struct Stats {
  std::vector<double> v;
  double median() {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0 : v[v.size() / 2];
  }
  double mean() const {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? 0 : s / v.size();
  }
};

}  // namespace

int main(int argc, char** argv) {
  int frames = 30, width = 1920, height = 1080, samples = 4, png_level = 3, beads = 2291, encoder_threads = 0;
  std::string backend = "osmesa", preset = "veryfast", tune;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--frames")
      frames = std::stoi(v);
    else if (a == "--width")
      width = std::stoi(v);
    else if (a == "--height")
      height = std::stoi(v);
    else if (a == "--samples")
      samples = std::stoi(v);
    else if (a == "--backend")
      backend = v;
    else if (a == "--preset")
      preset = v;
    else if (a == "--png-level")
      png_level = std::stoi(v);
    else if (a == "--beads")
      beads = std::stoi(v);
    else if (a == "--tune")
      tune = v;
    else if (a == "--encoder-threads")
      encoder_threads = std::stoi(v);
    else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 2;
    }
  }

  // 2291 beads at random, non-overlapping in (x, y) where possible, heights across the gap.
  sim::Snapshot s;
  s.lx = s.ly = 60e-3;
  s.h = 1.8e-3;
  s.diameter = 1e-3;
  s.time = 12.34;
  s.b = 0.03;
  std::mt19937 gen(42);
  std::uniform_real_distribution<double> ux(0.5e-3, 59.5e-3), uz(0.585e-3, 1.215e-3);
  for (int i = 0; i < beads; ++i) s.pos.push_back({ux(gen), ux(gen), uz(gen)});

  render::Renderer r(backend == "egl" ? render::Backend::egl : render::Backend::osmesa, false);
  std::printf("context: %s\n", r.context().description().c_str());
  std::printf("%d beads, %dx%d, %d MSAA samples, %d frames, LP_NUM_THREADS=%s\n", static_cast<int>(s.size()), width,
              height, samples, frames, std::getenv("LP_NUM_THREADS") ? std::getenv("LP_NUM_THREADS") : "(default)");
  std::printf("%-6s %12s %12s %12s %12s\n", "view", "draw ms", "png ms", "h264 ms", "png KiB");

  const auto tmp = std::filesystem::temp_directory_path() / "magbeads_render_bench.mp4";
  for (const char* name : {"top", "side"}) {
    sim::ViewSpec v;
    v.view = std::string(name) == "top" ? sim::ViewSpec::Projection::top : sim::ViewSpec::Projection::side;
    v.width = width;
    v.height = height;
    v.antialias = samples;
    Stats draw, png, h264, build, order, upload, raster, readback, overlay;
    double cpu_draw = 0, cpu_h264 = 0;  // CPU time of every thread of the process [ms]
    std::size_t png_bytes = 0;
    render::VideoWriter movie;
    movie.set_preset(preset);
    movie.set_threads(encoder_threads);
    movie.set_tune(tune);
    movie.open(tmp.string(), width, height, 30.0, 23);
    render::Image img;
    r.render_into(render::build_frame(s, v), width, height, samples, img);  // warm-up: FBO, shader JIT
    for (int k = 0; k < frames; ++k) {
      s.time += 1.0 / 30.0;
      for (auto& p : s.pos) p[2] = 0.585e-3 + std::fmod(p[2] + 0.01e-3, 0.63e-3);
      double c0 = cpu_ms();
      auto t0 = std::chrono::steady_clock::now();
      const render::Frame f = render::build_frame(s, v);
      build.v.push_back(ms_since(t0));
      r.render_into(f, width, height, samples, img);  // as the Filmer does: one buffer per view
      draw.v.push_back(ms_since(t0));
      cpu_draw += cpu_ms() - c0;
      const auto& tm = r.last_timings();
      order.v.push_back(tm.order);
      upload.v.push_back(tm.upload);
      raster.v.push_back(tm.raster);
      readback.v.push_back(tm.readback);
      overlay.v.push_back(tm.overlay);
      t0 = std::chrono::steady_clock::now();
      png_bytes = render::encode_png(img, false, png_level).size();
      png.v.push_back(ms_since(t0));
      // The encoder's own threads work on after add_frame() returns: their CPU time is counted
      // from here to the next frame's encode (the PNG encode above is outside the window).
      c0 = cpu_ms();
      t0 = std::chrono::steady_clock::now();
      movie.add_frame(img);
      h264.v.push_back(ms_since(t0));
      cpu_h264 += cpu_ms() - c0;
    }
    const double convert = movie.convert_ms() / frames;
    double c0 = cpu_ms();
    const auto t0 = std::chrono::steady_clock::now();
    movie.close();
    cpu_h264 += cpu_ms() - c0;
    const double flush = ms_since(t0) / frames;  // encoder lookahead drained at close
    std::printf("%-6s %12.1f %12.1f %12.1f %12zu   (median; mean draw %.1f, h264 incl. flush %.1f)\n", name,
                draw.median(), png.median(), h264.median(), png_bytes / 1024, draw.mean(), h264.mean() + flush);
    std::printf(
        "%-6s draw = frame %.2f + order/cull %.2f + upload %.2f + raster %.2f + read-back %.2f + overlay %.2f ms "
        "(medians)\n",
        name, build.median(), order.median(), upload.median(), raster.median(), readback.median(), overlay.median());
    std::printf(
        "%-6s CPU time per frame, every thread: draw %.1f ms, h264 %.1f ms (of which RGBA -> yuv420p %.1f ms; "
        "preset %s, tune %s, %d encoder threads)\n",
        name, cpu_draw / frames, cpu_h264 / frames, convert, preset.c_str(), tune.empty() ? "none" : tune.c_str(),
        encoder_threads);
    std::printf("%-6s H.264 movie: %.0f KiB a frame\n", name,
                static_cast<double>(std::filesystem::file_size(tmp)) / 1024.0 / frames);
  }
  std::filesystem::remove(tmp);
  return 0;
}
