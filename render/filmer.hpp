// Filming a run: every view of p.output.views as a camera at a fixed rate of simulated time.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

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
///
/// Movies are written in segments, <outdir>/<name>.segments/NNNNNN.mp4, one per stretch
/// between checkpoints (checkpoint() closes the current one), and joined into <name>.mp4 by
/// finish() without re-encoding.  A killed run loses only the segment it was filming; resume()
/// drops it and continues from the checkpoint's cursor, re-rendering the same frames (the
/// simulation is deterministic), so the joined movie has every frame exactly once.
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
  /// Closes the current segment of every movie and returns the filming cursor (per view:
  /// next frame index, closed segments), for a checkpoint.
  std::vector<std::int64_t> checkpoint();
  /// Continues from a cursor that checkpoint() returned: deletes segments filmed after it.
  /// Throws std::runtime_error when the cursor does not fit these views or a segment is missing.
  void resume(const std::vector<std::int64_t>& cursor);
  /// Closes all movies and joins each into <name>.mp4 (renamed into place); the segments are
  /// removed unless keep_segments (a checkpoint stays behind for --resume).  Idempotent;
  /// called by the destructor.
  void finish(bool keep_segments = false);
  /// Frames written so far by view i (for tests and logs).
  long frames(std::size_t view) const;
  /// Number of views.
  std::size_t views() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace magbeads::render
