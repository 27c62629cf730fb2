#include "render/filmer.hpp"

#include "render/frame.hpp"
#include "render/image.hpp"
#include "render/renderer.hpp"
#include "render/video.hpp"
#include "sim/io/snapshot.hpp"
#include "sim/model/params.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <vector>

namespace magbeads::render {

namespace {

struct ViewState {
  sim::ViewSpec spec;
  long next_k = 0;                     // index of the next frame to write
  long segments = 0;                   // closed movie segments
  std::unique_ptr<VideoWriter> movie;  // the open segment, if any
  std::string png_dir;                 // empty = no PNGs
  Image image;                         // pixel buffer reused for every frame of this view
};

}  // namespace

struct Filmer::Impl {
  std::string outdir;
  sim::GlBackend backend = sim::GlBackend::osmesa;
  std::vector<ViewState> views;
  std::unique_ptr<Renderer> renderer;
  bool finished = false;
  bool segmented = false;  // the run checkpoints: no B-frames, so segments join by stream copy

  std::filesystem::path segment_dir(const ViewState& v) const {
    return std::filesystem::path(outdir) / (v.spec.name + ".segments");
  }
  std::filesystem::path segment(const ViewState& v, long k) const {
    char name[32];
    std::snprintf(name, sizeof name, "%06ld.mp4", k);
    return segment_dir(v) / name;
  }
  void close_segment(ViewState& v) {
    if (!v.movie) return;
    std::unique_ptr<VideoWriter> movie = std::move(v.movie);
    movie->close();
    ++v.segments;
  }
};

Filmer::Filmer(const sim::Params& p, const std::string& outdir) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.outdir = outdir;
  m.backend = p.output.gl;
  m.segmented = p.output.checkpoint_interval > 0 || p.output.checkpoint_wall_interval > 0;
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
          std::filesystem::create_directories(m.segment_dir(v));
          auto movie = std::make_unique<VideoWriter>();
          movie->set_b_frames(!m.segmented);
          movie->open(m.segment(v, v.segments).string(), v.spec.width, v.spec.height, v.spec.fps, v.spec.quality);
          v.movie = std::move(movie);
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

std::vector<std::int64_t> Filmer::checkpoint() {
  Impl& m = *impl_;
  std::vector<std::int64_t> cursor;
  for (ViewState& v : m.views) {
    m.close_segment(v);
    cursor.push_back(v.next_k);
    cursor.push_back(v.segments);
  }
  return cursor;
}

void Filmer::resume(const std::vector<std::int64_t>& cursor) {
  Impl& m = *impl_;
  if (cursor.size() != 2 * m.views.size())
    throw std::runtime_error("the checkpoint's filming cursor is for " + std::to_string(cursor.size() / 2) +
                             " view(s), the scene has " + std::to_string(m.views.size()));
  for (std::size_t i = 0; i < m.views.size(); ++i) {
    ViewState& v = m.views[i];
    v.next_k = static_cast<long>(cursor[2 * i]);
    v.segments = static_cast<long>(cursor[2 * i + 1]);
    if (!v.spec.mp4) continue;
    for (long k = 0; k < v.segments; ++k)
      if (!std::filesystem::exists(m.segment(v, k)))
        throw std::runtime_error("movie segment " + m.segment(v, k).string() +
                                 " is missing; the movie cannot be continued");
    // Segments (and half-written ones) filmed after the checkpoint are filmed again.
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(m.segment_dir(v), ec)) {
      const std::string name = e.path().filename().string();
      const long k = std::atol(name.c_str());
      if (name.size() > 4 && (name.substr(name.size() - 5) == ".part" || k >= v.segments))
        std::filesystem::remove(e.path());
    }
  }
}

void Filmer::finish(bool keep_segments) {
  Impl& m = *impl_;
  if (m.finished) return;
  m.finished = true;
  std::string errors;
  for (ViewState& v : m.views) {
    try {
      m.close_segment(v);
      if (v.segments == 0) continue;
      const std::string movie = (std::filesystem::path(m.outdir) / (v.spec.name + ".mp4")).string();
      std::vector<std::string> parts;
      for (long k = 0; k < v.segments; ++k) parts.push_back(m.segment(v, k).string());
      if (parts.size() == 1 && !keep_segments) {
        std::filesystem::rename(parts[0], movie);
      } else {
        concat_mp4(parts, movie);
      }
      if (!keep_segments) std::filesystem::remove_all(m.segment_dir(v));
    } catch (const std::exception& e) {
      errors += std::string(errors.empty() ? "" : "; ") + e.what();
    }
  }
  if (!errors.empty()) throw VideoError(errors);
}

long Filmer::frames(std::size_t view) const { return impl_->views.at(view).next_k; }
std::size_t Filmer::views() const { return impl_->views.size(); }

}  // namespace magbeads::render
