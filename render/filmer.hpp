// Filming a run: every view of p.output.views as a camera at a fixed rate of simulated time.
#pragma once

#include <memory>
#include <string>

namespace magbeads::sim {
struct Params;
struct Snapshot;
}  // namespace magbeads::sim

namespace magbeads::render {

/// Writes one movie (<outdir>/<name>.mp4) and/or PNG sequence (<outdir>/<name>/frame_%06d.png)
/// per view.  Frame k of a view shows the simulation at t = k * interval: capture() renders a
/// view when s.time has reached its next frame time (a snapshot later than several frame times
/// fills them all with the same picture, so movie time stays proportional to simulated time).
/// Constructing with no views creates no GL context.  The destructor finishes the movies.
class Filmer {
 public:
  /// Validates the views (mp4 sizes must be even; names must be plain file names) and, if
  /// there are any, creates the GL context with p.output.gl.  Throws std::invalid_argument /
  /// GlError.
  Filmer(const sim::Params& p, const std::string& outdir);
  ~Filmer();
  Filmer(const Filmer&) = delete;
  Filmer& operator=(const Filmer&) = delete;

  /// Earliest simulated time [s] at which a view wants a frame; +infinity with no views.
  double next_time() const;
  /// Renders and writes every view whose next frame time is <= s.time (+1e-9 s).
  void capture(const sim::Snapshot& s);
  /// Closes all movies (renamed into place).  Idempotent; called by the destructor.
  void finish();
  /// Frames written so far by view i (for tests and logs).
  long frames(std::size_t view) const;
  /// Number of views.
  std::size_t views() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace magbeads::render
