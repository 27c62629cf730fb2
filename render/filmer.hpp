// Filming a run: every view of p.output.views and every film of p.output.films (views and
// strip charts laid out in one frame) as a camera at a fixed rate of simulated time.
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

/// How a Filmer does its work.
struct FilmerOptions {
  /// Draw and encode on a thread of the Filmer's own while the caller goes on (capture() only
  /// copies the snapshot and queues it, waiting when two frames are already queued): frames cost
  /// the simulation nothing while a core is idle, as when it runs on fewer threads than there
  /// are cores.  false: capture() draws and encodes before it returns.
  bool background = false;
};

/// Writes one movie (<outdir>/<name>.mp4) and/or PNG sequence (<outdir>/<name>/frame_%06d.png)
/// per view and per film.  Frame k of a view or film shows the simulation at t = k * interval:
/// capture() renders it when s.time has reached its next frame time (a snapshot later than
/// several frame times fills them all with the same picture, so movie time stays proportional
/// to simulated time).  A film's charts plot the rows given to add_row() up to the frame's time.
/// Constructing with no views and no films creates no GL context.  The destructor finishes the
/// movies.
///
/// Movies are written in segments, <outdir>/<name>.segments/NNNNNN.mp4, one per stretch
/// between checkpoints (checkpoint() closes the current one), and joined into <name>.mp4 by
/// finish() without re-encoding.  A killed run loses only the segment it was filming; resume()
/// drops it and continues from the checkpoint's cursor, re-rendering the same frames (the
/// simulation is deterministic), so the joined movie has every frame exactly once.
class Filmer {
 public:
  /// Validates the views and films (mp4 sizes must be even; names must be plain file names; a
  /// film's panels must fit its size) and, if there are any, creates the GL context with
  /// p.output.gl.  Throws std::invalid_argument / GlError.
  Filmer(const sim::Params& p, const std::string& outdir, FilmerOptions options = {});
  ~Filmer();
  Filmer(const Filmer&) = delete;
  Filmer& operator=(const Filmer&) = delete;

  /// Earliest simulated time [s] at which a view or film wants a frame; +infinity with none.
  double next_time() const;
  /// Renders and writes every view and film whose next frame time is <= s.time (+1e-9 s).
  void capture(const sim::Snapshot& s);
  /// One row of observables.csv or structure.csv (its header line and the row's line), for the
  /// films' charts; rows come in time order, each before the frames of its time.
  void add_row(const std::string& header, const std::string& row);
  /// Closes the current segment of every movie and returns the filming cursor (per view, then
  /// per film: next frame index, closed segments), for a checkpoint.
  std::vector<std::int64_t> checkpoint();
  /// Continues from a cursor that checkpoint() returned: deletes segments filmed after it.
  /// Throws std::runtime_error when the cursor does not fit these views or a segment is missing.
  void resume(const std::vector<std::int64_t>& cursor);
  /// Closes all movies and joins each into <name>.mp4 (renamed into place); the segments are
  /// removed unless keep_segments (a checkpoint stays behind for --resume).  Idempotent;
  /// called by the destructor.
  void finish(bool keep_segments = false);
  /// Frames written so far by view i (i < views()) or film i - views() (for tests and logs).
  long frames(std::size_t i) const;
  /// Number of views.
  std::size_t views() const;
  /// Number of films.
  std::size_t films() const;
  /// Frame size [px] of film i (its given size, or its grid's, made even).
  std::pair<int, int> film_size(std::size_t i) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace magbeads::render
