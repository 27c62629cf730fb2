// Design note: a whole run, from constant Params to files in an output folder.
//
//   scene -> Params -> initial State -> World::step() repeatedly -> on their own
//   cadences: observables rows, snapshots, filmed frames (through RunHooks, so
//   the simulation library knows nothing of GL) -> summary.json.
// The output folder holds scene.resolved.yaml, observables.csv, snapshots/ and
// summary.json.  Every file is written under a temporary name and renamed, and
// a folder that already holds files is never written into without `force`.
#pragma once

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>

#include "sim/io/snapshot.hpp"
#include "sim/model/outcome.hpp"
#include "sim/model/params.hpp"
#include "sim/physics/world.hpp"

namespace magbeads::sim {

/// Where a run stands, for a progress display (RunOptions::progress).
struct RunProgress {
  double t = 0.0;          ///< simulated time [s]
  double t_end = 0.0;      ///< simulated time at the end of the run, run.duration [s]
  std::int64_t steps = 0;  ///< steps this process has taken (since the start, or since the resume)
  double elapsed = 0.0;    ///< wall-clock time since this process's first step [s]
  bool final = false;      ///< the last report of the run: its steps have stopped
};

/// The trailing window [s] of summary.json's "last_2s" averages of E_k, E_m and epsilon, and of
/// the sweep table's epsilon columns: the paper's last 2 s (Eq. 7-8), fixed by the key's name.
/// The scene's analysis.window (2 s by default) sets only the `analysis:` observables' window.
inline constexpr double last_window = 2.0;

/// What the caller films (the renderer lives outside the simulation library).
struct RunHooks {
  /// Simulated time of the next frame any view wants [s]; +inf for none.
  std::function<double()> next_frame_time;
  /// Renders the views that are due for this snapshot.
  std::function<void(const Snapshot&)> frame;
  /// Finalises movies (also called when the run fails or is interrupted); keep_segments is true
  /// when a checkpoint stays behind for --resume, so the movie segments must stay too.
  std::function<void(bool keep_segments)> finish;
  /// At a checkpoint: closes the current movie segments and returns the filming cursor
  /// (stored in the checkpoint, RunCursor::film).
  std::function<std::vector<std::int64_t>()> checkpoint;
  /// On --resume, before the first frame: continue from a checkpoint's filming cursor.
  std::function<void(const std::vector<std::int64_t>&)> resume;
};

/// How to run.
struct RunOptions {
  std::string outdir;      ///< output folder
  bool force = false;      ///< write into a folder that already holds files
  bool resume = false;     ///< continue the run in outdir from its checkpoint.bin
  std::string scene_path;  ///< for the summary
  RunHooks hooks;          ///< filming, if any
  /// Makes the hooks once the output folder exists (called only when views exist).
  std::function<RunHooks(const std::string& outdir)> make_hooks;
  /// Progress, if any: called after every stretch of steps, and once more (final) when they stop.
  std::function<void(const RunProgress&)> progress;
};

/// A plain copy of the world's beads (lab frame), with forces if asked.
Snapshot take_snapshot(const World& w, bool with_forces);

/// Checks that outdir can be used: absent, empty, or force.  Returns an error message or "".
std::string check_outdir(const std::string& outdir, bool force);

/// Runs p into opt.outdir; reports what runs and problems on log, progress to opt.progress.
RunOutcome run_scene(const Params& p, const RunOptions& opt, std::ostream& log);

/// Writes text to path atomically: path.tmp, fsync, rename.
void write_file_atomic(const std::string& path, const std::string& text);

/// Set by SIGINT/SIGTERM handlers: the run loop stops after the current step.
void request_stop();

}  // namespace magbeads::sim
