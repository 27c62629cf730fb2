#include "render/filmer.hpp"

#include "render/frame.hpp"
#include "render/image.hpp"
#include "render/renderer.hpp"
#include "render/video.hpp"
#include "sim/params.hpp"
#include "sim/snapshot.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <vector>

namespace magbeads::render {

namespace {

struct ViewState {
  sim::ViewSpec spec;
  long next_k = 0;       // index of the next frame to write
  std::unique_ptr<VideoWriter> movie;
  std::string png_dir;   // empty = no PNGs
  Image image;           // pixel buffer reused for every frame of this view
};

}  // namespace

struct Filmer::Impl {
  std::string outdir;
  sim::GlBackend backend = sim::GlBackend::osmesa;
  std::vector<ViewState> views;
  std::unique_ptr<Renderer> renderer;
  bool finished = false;
};

Filmer::Filmer(const sim::Params& p, const std::string& outdir) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.outdir = outdir;
  m.backend = p.output.gl;
  for (const sim::ViewSpec& v : p.output.views) {
    const std::string where = "output.views '" + v.name + "': ";
    if (v.name.empty() || v.name.find('/') != std::string::npos || v.name == "." || v.name == "..")
      throw std::invalid_argument(where + "name must be a plain file name");
    if (!(v.interval > 0.0)) throw std::invalid_argument(where + "interval must be positive");
    if (v.width <= 0 || v.height <= 0) throw std::invalid_argument(where + "width and height must be positive");
    if (v.mp4 && (v.width % 2 || v.height % 2))
      throw std::invalid_argument(where + "mp4 needs even width and height, got " + std::to_string(v.width) + "x" +
                                  std::to_string(v.height));
    if (!v.mp4 && !v.png) throw std::invalid_argument(where + "neither mp4 nor png is enabled");
    for (const ViewState& other : m.views)
      if (other.spec.name == v.name) throw std::invalid_argument(where + "two views with the same name");
    ViewState st;
    st.spec = v;
    m.views.push_back(std::move(st));
  }
  if (m.views.empty()) return;
  std::filesystem::create_directories(outdir);
  m.renderer = std::make_unique<Renderer>(m.backend);
}

Filmer::~Filmer() {
  try {
    finish();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "magbeads: error finishing views: %s\n", e.what());
  }
}

double Filmer::next_time() const {
  double t = std::numeric_limits<double>::infinity();
  if (impl_->finished) return t;
  for (const ViewState& v : impl_->views) t = std::min(t, static_cast<double>(v.next_k) * v.spec.interval);
  return t;
}

void Filmer::capture(const sim::Snapshot& s) {
  Impl& m = *impl_;
  if (m.finished) throw std::logic_error("Filmer::capture after finish()");
  const double eps = 1e-9;
  for (ViewState& v : m.views) {
    const double due = static_cast<double>(v.next_k) * v.spec.interval;
    if (s.time + eps < due) continue;
    // All frame times up to s.time show this snapshot.
    const long last_k = static_cast<long>(std::floor((s.time + eps) / v.spec.interval));
    const Frame frame = build_frame(s, v.spec);
    m.renderer->render_into(frame, v.spec.width, v.spec.height, v.spec.antialias, v.image);
    const Image& img = v.image;
    for (long k = v.next_k; k <= std::max(last_k, v.next_k); ++k) {
      if (v.spec.mp4) {
        if (!v.movie) {
          v.movie = std::make_unique<VideoWriter>();
          v.movie->open((std::filesystem::path(m.outdir) / (v.spec.name + ".mp4")).string(), v.spec.width,
                        v.spec.height, v.spec.fps, v.spec.quality);
        }
        v.movie->add_frame(img);
      }
      if (v.spec.png) {
        if (v.png_dir.empty()) {
          v.png_dir = (std::filesystem::path(m.outdir) / v.spec.name).string();
          std::filesystem::create_directories(v.png_dir);
        }
        char name[32];
        std::snprintf(name, sizeof name, "frame_%06ld.png", k);
        write_png((std::filesystem::path(v.png_dir) / name).string(), img);
      }
    }
    v.next_k = std::max(last_k, v.next_k) + 1;
  }
}

void Filmer::finish() {
  Impl& m = *impl_;
  if (m.finished) return;
  m.finished = true;
  std::string errors;
  for (ViewState& v : m.views) {
    if (!v.movie) continue;
    try {
      v.movie->close();
    } catch (const std::exception& e) {
      errors += std::string(errors.empty() ? "" : "; ") + e.what();
    }
  }
  if (!errors.empty()) throw VideoError(errors);
}

long Filmer::frames(std::size_t view) const { return impl_->views.at(view).next_k; }
std::size_t Filmer::views() const { return impl_->views.size(); }

}  // namespace magbeads::render
