// Design note: what the Filmer does with a snapshot.
//
// Views and films are both streams: a picture every `interval` of simulated time, written to
// an MP4 (in segments between checkpoints) and/or a PNG sequence.  A view's picture is its
// Frame drawn by the Renderer; a film's is a page (render/page.hpp, the layout of `magbeads
// panel`): its views drawn at their own sizes, with one overlay font for all of them, and its
// strip charts (render/chart.hpp) of the rows given to add_row(), under their labels.
//
// The work goes through one queue of jobs (a chart row, a frame of a stream, the close of the
// segments) run in order, either at once by the caller or, with FilmerOptions::background, by a
// thread of the Filmer's own that owns the GL context and the encoders.  The caller's side
// keeps only the frame cursors (next_time() needs no lock); checkpoint(), resume() and finish()
// first wait until the queue is empty, so a checkpoint never names a frame that is not in a
// closed segment, and a failure on the thread comes out of the next call.
#include "render/filmer.hpp"

#include "render/chart.hpp"
#include "render/colormap.hpp"
#include "render/frame.hpp"
#include "render/image.hpp"
#include "render/layout.hpp"
#include "render/overlay.hpp"
#include "render/page.hpp"
#include "render/renderer.hpp"
#include "render/video.hpp"
#include "sim/io/snapshot.hpp"
#include "sim/model/columns.hpp"
#include "sim/model/params.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <exception>
#include <filesystem>
#include <future>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace magbeads::render {

namespace {

// A film's page: where its panels go, its fixed part (page colour and labels), its charts.
struct FilmPage {
  sim::FilmSpec spec;
  PageLayout page;
  Image base;                                       // page colour and labels
  std::vector<std::unique_ptr<StripChart>> charts;  // per panel; null for views
  std::vector<Image> panel;                         // per panel: its last picture
  float overlay_px = 0;                             // one overlay font for the film's views
};

// One view or film: what it writes, and where it stands.
struct Stream {
  std::string name;
  double interval = 1.0, fps = 30.0;
  int width = 0, height = 0, quality = 23;
  bool mp4 = true, png = false;
  int view = -1;  // index into Impl::view_specs, or
  int film = -1;  // index into Impl::pages
  // The caller's side: the next frame to queue.
  long next_k = 0;
  // The worker's side (the caller's only while the queue is empty).
  long segments = 0;                   // closed movie segments
  std::unique_ptr<VideoWriter> movie;  // the open segment, if any
  std::string png_dir;                 // empty = no PNGs yet
  Image image;                         // pixel buffer reused for every frame
};

// A stream filmed as a view or a film says (the filming fields ViewSpec and FilmSpec share), of
// a frame of width x height pixels.
template <class Spec>
Stream stream_of(const Spec& s, int width, int height) {
  Stream st;
  st.name = s.name;
  st.interval = s.interval;
  st.fps = s.fps;
  st.quality = s.quality;
  st.mp4 = s.mp4;
  st.png = s.png;
  st.width = width;
  st.height = height;
  return st;
}

// A job of the queue.
struct Job {
  enum class Kind { row, frame, close } kind = Kind::row;
  std::string header, row;                    // kind row
  std::size_t stream = 0;                     // kind frame
  std::shared_ptr<const sim::Snapshot> snap;  // kind frame
  long k0 = 0, k1 = 0;                        // kind frame: the frame indices it fills
};

// The ink that reads on a background: black on light, white on dark.
glm::vec4 ink_on(const glm::vec4& bg) {
  const float lum = 0.2126f * bg.r + 0.7152f * bg.g + 0.0722f * bg.b;
  return lum < 0.5f ? glm::vec4(1.0f) : glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
}

std::array<std::uint8_t, 4> rgba8(const glm::vec4& c) {
  const auto c8 = [](float v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
  return {c8(c.r), c8(c.g), c8(c.b), 255};
}

// A film's page, laid out once: throws std::invalid_argument when its panels do not fit.
FilmPage make_page(const sim::Params& p, const sim::FilmSpec& f, const std::string& where) {
  FilmPage fp;
  fp.spec = f;
  const glm::vec4 bg = parse_color(f.background), ink = ink_on(bg);
  const int chart_px = std::max(6, f.font_size * 3 / 4);
  std::vector<PageCell> cells;
  for (const sim::FilmPanel& panel : f.panels) {
    if (panel.kind == sim::FilmPanel::Kind::view) {
      cells.push_back({panel.view.width, panel.view.height, panel.label, panel.row_span, panel.column_span});
      fp.overlay_px = std::max(fp.overlay_px, static_cast<float>(default_font_px(panel.view.width, panel.view.height)));
      fp.charts.emplace_back();
      continue;
    }
    const sim::ChartSpec& c = panel.chart;
    ChartStyle st;
    st.column = c.column;
    st.t0 = 0.0;
    st.t1 = p.run.duration;
    if (c.range.size() == 2) {
      st.lo = c.range[0];
      st.hi = c.range[1];
    } else if (const auto known = sim::chart_known_range(p, c.column)) {
      st.lo = (*known)[0];
      st.hi = (*known)[1];
    } else {
      throw std::invalid_argument(where + "chart of " + c.column + " needs a range");
    }
    st.curve = parse_color(c.color);
    st.ink = ink;
    st.background = bg;
    st.font_px = chart_px;
    fp.charts.push_back(std::make_unique<StripChart>(st, c.width, c.height));
    cells.push_back({c.width, c.height, panel.label, panel.row_span, panel.column_span});
  }
  try {
    fp.page = layout_page(cells, f.columns, f.padding, f.font_size, f.width, f.height, true);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + e.what() + " (set width and height to 0 for the panels' own size)");
  }
  fp.base = Image(fp.page.width, fp.page.height, rgba8(bg));
  for (const auto& label : fp.page.labels)
    if (label) draw_text(fp.base, label->text, label->x, label->y, label->px, ink);
  fp.panel.resize(f.panels.size());
  return fp;
}

}  // namespace

struct Filmer::Impl {
  std::string outdir;
  sim::GlBackend backend = sim::GlBackend::osmesa;
  bool segmented = false;  // the run checkpoints: no B-frames, so segments join by stream copy
  bool finished = false;
  std::vector<sim::ViewSpec> view_specs;
  std::vector<FilmPage> pages;
  std::vector<Stream> streams;
  std::unique_ptr<SeriesTable> table;  // the charts' rows (the worker's side)
  std::unique_ptr<Renderer> renderer;  // created and used on the thread that draws

  // The encoder's settings (see start()).
  std::string preset = "ultrafast", tune;
  int encoder_threads = 0;

  // The queue and its thread (background only).
  bool background = false;
  std::thread worker;
  std::mutex mutex;
  std::condition_variable wake, idle;
  std::deque<Job> jobs;
  int queued_frames = 0;
  bool busy = false, stop = false;
  std::exception_ptr failure;
  static constexpr int kMaxQueuedFrames = 2;

  std::filesystem::path segment_dir(const Stream& v) const {
    return std::filesystem::path(outdir) / (v.name + ".segments");
  }
  std::filesystem::path segment(const Stream& v, long k) const {
    char name[32];
    std::snprintf(name, sizeof name, "%06ld.mp4", k);
    return segment_dir(v) / name;
  }
  void close_segment(Stream& v) {
    if (!v.movie) return;
    std::unique_ptr<VideoWriter> movie = std::move(v.movie);
    movie->close();
    ++v.segments;
  }

  // --- The worker's side: what a job does.

  void draw_film(Stream& v, const sim::Snapshot& s) {
    FilmPage& fp = pages[static_cast<std::size_t>(v.film)];
    for (std::size_t i = 0; i < fp.spec.panels.size(); ++i) {
      const sim::FilmPanel& panel = fp.spec.panels[i];
      if (fp.charts[i]) {
        fp.charts[i]->draw(table->series(panel.chart.column), s.time, fp.panel[i]);
      } else {
        Frame frame = build_frame(s, panel.view);
        frame.overlays.font_px = fp.overlay_px;
        renderer->render_into(frame, panel.view.width, panel.view.height, panel.view.antialias, fp.panel[i]);
      }
    }
    v.image.width = fp.base.width;
    v.image.height = fp.base.height;
    v.image.rgba = fp.base.rgba;
    for (std::size_t i = 0; i < fp.panel.size(); ++i)
      v.image.blit(fp.panel[i], fp.page.images[i].x, fp.page.images[i].y);
  }

  void write_frames(Stream& v, long k0, long k1) {
    for (long k = k0; k <= k1; ++k) {
      if (v.mp4) {
        if (!v.movie) {
          std::filesystem::create_directories(segment_dir(v));
          auto movie = std::make_unique<VideoWriter>();
          movie->set_b_frames(!segmented);
          movie->set_preset(preset);
          movie->set_tune(tune);
          movie->set_threads(encoder_threads);
          movie->open(segment(v, v.segments).string(), v.width, v.height, v.fps, v.quality);
          v.movie = std::move(movie);
        }
        v.movie->add_frame(v.image);
      }
      if (v.png) {
        if (v.png_dir.empty()) {
          v.png_dir = (std::filesystem::path(outdir) / v.name).string();
          std::filesystem::create_directories(v.png_dir);
        }
        char name[32];
        std::snprintf(name, sizeof name, "frame_%06ld.png", k);
        write_png((std::filesystem::path(v.png_dir) / name).string(), v.image);
      }
    }
  }

  void run(const Job& job) {
    switch (job.kind) {
      case Job::Kind::row: table->add_row(job.header, job.row); break;
      case Job::Kind::close:
        for (Stream& v : streams) close_segment(v);
        break;
      case Job::Kind::frame: {
        Stream& v = streams[job.stream];
        if (v.view >= 0) {
          const sim::ViewSpec& spec = view_specs[static_cast<std::size_t>(v.view)];
          renderer->render_into(build_frame(*job.snap, spec), spec.width, spec.height, spec.antialias, v.image);
        } else {
          draw_film(v, *job.snap);
        }
        write_frames(v, job.k0, job.k1);
        break;
      }
    }
  }

  // --- The queue.

  void submit(Job job) {
    if (!background) {
      run(job);
      return;
    }
    std::unique_lock<std::mutex> lock(mutex);
    if (job.kind == Job::Kind::frame) {
      idle.wait(lock, [&] { return queued_frames < kMaxQueuedFrames || failure; });
      ++queued_frames;
    }
    if (failure) std::rethrow_exception(failure);
    jobs.push_back(std::move(job));
    wake.notify_one();
  }

  // Waits until every job queued has run; rethrows the thread's failure.
  void drain() {
    if (!background) return;
    std::unique_lock<std::mutex> lock(mutex);
    idle.wait(lock, [&] { return (jobs.empty() && !busy) || failure; });
    if (failure) std::rethrow_exception(failure);
  }

  void work(std::promise<void>& started) {
    try {
      renderer = std::make_unique<Renderer>(backend);
      started.set_value();
    } catch (...) {
      started.set_exception(std::current_exception());
      return;
    }
    std::unique_lock<std::mutex> lock(mutex);
    for (;;) {
      wake.wait(lock, [&] { return stop || !jobs.empty(); });
      if (jobs.empty()) break;  // stop, and nothing left
      Job job = std::move(jobs.front());
      jobs.pop_front();
      busy = true;
      lock.unlock();
      std::exception_ptr err;
      try {
        run(job);
      } catch (...) {
        err = std::current_exception();
      }
      lock.lock();
      busy = false;
      if (job.kind == Job::Kind::frame) --queued_frames;
      if (err && !failure) {
        failure = err;
        jobs.clear();
        queued_frames = 0;
      }
      idle.notify_all();
    }
    lock.unlock();
    renderer.reset();  // the GL context goes on the thread that made it current
  }

  // Where the work goes.  In the caller's thread the simulation waits for each frame, so the
  // frame may use every core: llvmpipe's threads draw it and x264 encodes it on sliced threads
  // within add_frame() ("zerolatency"), none of them left running while the simulation steps
  // (its threads meet at spinning barriers, and a core taken from one of them stalls both).
  // In the background the frame should take one core, the one the simulation leaves idle:
  // llvmpipe on one thread, x264 on one.  The preset is libx264's fastest, "ultrafast": at the
  // same CRF it encodes a 1080p frame of the main case in a quarter of "veryfast"'s CPU time
  // (6-11 ms against 26-39), in 2.5-4 times the bytes (render_bench; docs/benchmarks.md).
  void start(bool in_background) {
    background = in_background;
    encoder_threads = background ? 1 : 0;
    tune = background ? "" : "zerolatency";
    if (background && !std::getenv("LP_NUM_THREADS")) ::setenv("LP_NUM_THREADS", "1", 0);
    if (!background) {
      renderer = std::make_unique<Renderer>(backend);
      return;
    }
    std::promise<void> started;
    std::future<void> ready = started.get_future();
    worker = std::thread([this, &started] { work(started); });
    try {
      ready.get();
    } catch (...) {
      worker.join();
      throw;
    }
  }

  void stop_worker() {
    if (!worker.joinable()) return;
    {
      std::lock_guard<std::mutex> lock(mutex);
      stop = true;
    }
    wake.notify_one();
    worker.join();
  }
};

Filmer::Filmer(const sim::Params& p, const std::string& outdir, FilmerOptions options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.outdir = outdir;
  m.backend = p.output.gl;
  m.segmented = p.output.checkpoint_interval > 0 || p.output.checkpoint_wall_interval > 0;
  auto check_name = [&](const std::string& name, const std::string& where) {
    if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..")
      throw std::invalid_argument(where + "name must be a plain file name");
    for (const Stream& other : m.streams)
      if (other.name == name) throw std::invalid_argument(where + "two views or films with the same name");
  };
  auto check_movie = [&](const std::string& where, double interval, bool mp4, bool png, int w, int h) {
    if (!(interval > 0.0)) throw std::invalid_argument(where + "interval must be positive");
    if (w <= 0 || h <= 0) throw std::invalid_argument(where + "width and height must be positive");
    if (mp4 && (w % 2 || h % 2))
      throw std::invalid_argument(where + "mp4 needs even width and height, got " + std::to_string(w) + "x" +
                                  std::to_string(h));
    if (!mp4 && !png) throw std::invalid_argument(where + "neither mp4 nor png is enabled");
  };
  for (const sim::ViewSpec& v : p.output.views) {
    const std::string where = "output.views '" + v.name + "': ";
    check_name(v.name, where);
    check_movie(where, v.interval, v.mp4, v.png, v.width, v.height);
    Stream st = stream_of(v, v.width, v.height);
    st.view = static_cast<int>(m.view_specs.size());
    m.view_specs.push_back(v);
    m.streams.push_back(std::move(st));
  }
  std::vector<std::string> columns;
  for (const sim::FilmSpec& f : p.output.films) {
    const std::string where = "output.films '" + f.name + "': ";
    check_name(f.name, where);
    if (f.panels.empty()) throw std::invalid_argument(where + "no panels");
    FilmPage page = make_page(p, f, where);
    check_movie(where, f.interval, f.mp4, f.png, page.page.width, page.page.height);
    for (const sim::FilmPanel& panel : f.panels)
      if (panel.kind == sim::FilmPanel::Kind::chart) columns.push_back(panel.chart.column);
    Stream st = stream_of(f, page.page.width, page.page.height);
    st.film = static_cast<int>(m.pages.size());
    m.pages.push_back(std::move(page));
    m.streams.push_back(std::move(st));
  }
  m.table = std::make_unique<SeriesTable>(columns);
  if (m.streams.empty()) return;
  std::filesystem::create_directories(outdir);
  m.start(options.background);
}

Filmer::~Filmer() {
  try {
    finish();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "magbeads: error finishing views: %s\n", e.what());
  }
  impl_->stop_worker();
}

double Filmer::next_time() const {
  double t = std::numeric_limits<double>::infinity();
  if (impl_->finished) return t;
  for (const Stream& v : impl_->streams) t = std::min(t, static_cast<double>(v.next_k) * v.interval);
  return t;
}

void Filmer::capture(const sim::Snapshot& s) {
  Impl& m = *impl_;
  if (m.finished) throw std::logic_error("Filmer::capture after finish()");
  const double eps = 1e-9;
  std::shared_ptr<const sim::Snapshot> shared;
  for (std::size_t i = 0; i < m.streams.size(); ++i) {
    Stream& v = m.streams[i];
    const double due = static_cast<double>(v.next_k) * v.interval;
    if (s.time + eps < due) continue;
    // All frame times up to s.time show this snapshot.
    const long last_k = std::max(static_cast<long>(std::floor((s.time + eps) / v.interval)), v.next_k);
    if (!shared) shared = std::make_shared<const sim::Snapshot>(s);
    Job job;
    job.kind = Job::Kind::frame;
    job.stream = i;
    job.snap = shared;
    job.k0 = v.next_k;
    job.k1 = last_k;
    m.submit(std::move(job));
    v.next_k = last_k + 1;
  }
}

void Filmer::add_row(const std::string& header, const std::string& row) {
  Impl& m = *impl_;
  if (m.finished || m.pages.empty()) return;
  Job job;
  job.kind = Job::Kind::row;
  job.header = header;
  job.row = row;
  m.submit(std::move(job));
}

std::vector<std::int64_t> Filmer::checkpoint() {
  Impl& m = *impl_;
  std::vector<std::int64_t> cursor;
  if (!m.streams.empty()) {
    Job close;
    close.kind = Job::Kind::close;
    m.submit(std::move(close));
    m.drain();
  }
  for (const Stream& v : m.streams) {
    cursor.push_back(v.next_k);
    cursor.push_back(v.segments);
  }
  return cursor;
}

void Filmer::resume(const std::vector<std::int64_t>& cursor) {
  Impl& m = *impl_;
  m.drain();
  if (cursor.size() != 2 * m.streams.size())
    throw std::runtime_error("the checkpoint's filming cursor is for " + std::to_string(cursor.size() / 2) +
                             " view(s) and film(s), the scene has " + std::to_string(m.streams.size()));
  for (std::size_t i = 0; i < m.streams.size(); ++i) {
    Stream& v = m.streams[i];
    v.next_k = static_cast<long>(cursor[2 * i]);
    v.segments = static_cast<long>(cursor[2 * i + 1]);
    if (!v.mp4) continue;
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
  try {
    m.drain();
  } catch (const std::exception& e) {
    errors = e.what();
  }
  m.stop_worker();
  for (Stream& v : m.streams) {
    try {
      m.close_segment(v);
      if (v.segments == 0) continue;
      const std::string movie = (std::filesystem::path(m.outdir) / (v.name + ".mp4")).string();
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

long Filmer::frames(std::size_t i) const { return impl_->streams.at(i).next_k; }
std::size_t Filmer::views() const { return impl_->view_specs.size(); }
std::size_t Filmer::films() const { return impl_->pages.size(); }
std::pair<int, int> Filmer::film_size(std::size_t i) const {
  const Stream& v = impl_->streams.at(impl_->view_specs.size() + i);
  return {v.width, v.height};
}

}  // namespace magbeads::render
