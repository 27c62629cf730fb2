// Design note: running a sweep (`magbeads sweep`) without knowing how it is spread.
//
//   load_sweep() (scene.hpp) -> Sweep: every variant's Params, validated up front
//   -> open_sweep_outdir() once, before anything is written: the folder's lock (held until
//      the process ends), its checks and logs/
//   -> run_variant() for each variant this process owns: run_scene() into
//      OUTDIR/<variant name>/ (which takes that folder's lock), or, with resume, continue it
//      from its checkpoint or skip it when it has finished; a failure becomes the row's
//      status, never an exception
//   -> rows gathered (by the caller: one process, or MPI rank 0)
//   -> write_sweep_table(): OUTDIR/sweep.csv and OUTDIR/sweep.json, atomically.
// The MPI glue lives in app/sweep.cpp; this file knows nothing of MPI.  A row travels
// between ranks as JSON text (row_to_json / row_from_json), which keeps every double
// bit for bit, so a table gathered over ranks equals the serial one.
#pragma once

#include <functional>
#include <iosfwd>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "sim/io/scene.hpp"
#include "sim/run/run.hpp"

namespace magbeads::sim {

/// One row of the sweep table: a variant, how its run ended and its final observables.
/// Observables a variant did not produce (failed, pending) are NaN (empty in CSV, null in JSON).
struct SweepRow {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  int index = 0;                      ///< variant index in Sweep::variants
  std::string variant;                ///< folder name under the sweep's folder
  std::vector<std::string> values;    ///< swept values as written ("1.2 mm")
  std::vector<double> si;             ///< swept values in SI units, NaN when not one number
  std::string status = "pending";     ///< ok | failed (numerical, I/O or refused) | interrupted | pending (not run)
  std::optional<RunOutcome> outcome;  ///< how the run ended; none when it was not run
  std::string error;                  ///< why it failed
  double wall_s = nan;                ///< wall-clock time of the run that finished the variant [s]
  double beads = nan;                 ///< N [1]
  double t_end_s = nan;               ///< simulated time reached [s]
  double epsilon = nan;               ///< E_m / E_k of the last-2-s averages (Eq. 7-8) [1]
  double epsilon_err = nan;           ///< standard error of epsilon from 10 consecutive blocks of the window [1]
  double epsilon_samples = nan;       ///< observables rows in the window [1]
  double e_k_J = nan;                 ///< E_k averaged over the last 2 s (Eq. 8) [J]
  double e_m_J = nan;                 ///< E_m averaged over the last 2 s (Eq. 7) [J]
  double contacts = nan;              ///< bead-bead contacts (overlapping pairs) at the end [1]
  double wall_contacts = nan;         ///< bead-wall contacts at the end [1]
  double contact_pairs = nan;         ///< first-neighbour pairs, |r_ij| < a (1 + 0.02), of the final snapshot [1]
  double d_z_over_a = nan;            ///< d_z = <|Delta z|> over first neighbours / a (Fig. 6) [1]
  double d_z_std_over_a = nan;        ///< its standard deviation over pairs / a [1]
  double d_rho_over_a = nan;          ///< d_rho = <Delta rho> over first neighbours / a (Fig. 6) [1]
  double d_rho_std_over_a = nan;      ///< its standard deviation over pairs / a [1]
  double chains = nan;                ///< connected components of the contact graph [1]
  double n_c = nan;                   ///< N_c, mean chain size, singletons included (Fig. 7) [1]
  double n_c_std = nan;               ///< its standard deviation over chains [1]
  // Stars and chains of the buckled phase (Sec. III-IV, analysis.hpp BuckledMeasures and
  // g_peaks): the window means of summary.json's "analysis" when the run has them
  // (analysis.structure for the first four, analysis.g_rho for the peaks), else the final snapshot.
  double lid_fraction = nan;        ///< fraction of beads at the lid, z - z_cell > (xi + h) / 2 [1]
  double stars = nan;               ///< lid beads whose >= 3 first neighbours are all floor beads [1]
  double star_bead_fraction = nan;  ///< fraction of beads in a star (centre or its neighbours) [1]
  double upright_fraction = nan;    ///< 3 (upright triangles) / N [1]
  double g_peak1_over_a = nan;      ///< first peak of g(rho) / a (Fig. 8) [1]
  double g_peak2_over_a = nan;      ///< second peak of g(rho) / a [1]
  double g_peak2_over_drho = nan;   ///< second peak / d_rho: 2 for zigzag chains, sqrt(3) for stars [1]
  double g_peak_ratio = nan;        ///< first / second peak height (Sec. IV: about 4) [1]
  double measures_samples = nan;    ///< structure samples behind the four first (0: the final snapshot) [1]
};

/// How to run a sweep.
struct SweepOptions {
  std::string outdir;      ///< the sweep's folder; variant v runs into outdir/v.name
  std::string scene_path;  ///< for the table and the runs' summaries
  bool force = false;      ///< write into a folder that already holds files
  bool resume = false;     ///< continue unfinished variants, skip finished ones
  /// Makes a variant's filming hooks (its views), as RunOptions::make_hooks.
  std::function<RunHooks(const Params& p, const std::string& outdir)> make_hooks;
  /// Makes a variant's progress report on its run log, as RunOptions::progress.
  std::function<std::function<void(const RunProgress&)>(std::ostream& run_log)> make_progress;
};

/// Checks, before anything is written, that the sweep can use opt.outdir: as check_outdir()
/// for a fresh sweep; with resume, that the folder exists and that every variant folder
/// in it was run with that variant's scene.  Returns "" or what is wrong.
std::string check_sweep_outdir(const Sweep& sw, const SweepOptions& opt);

/// Makes the sweep's folder ready: takes its lock for the rest of this process (a folder
/// another process holds is refused before anything is read or written there), checks it
/// (check_sweep_outdir()) and makes it and its logs/.  Returns ok, bad_input (refused: the
/// folder is in use, or check_sweep_outdir() said no) or io (a file operation failed), with
/// the reason in message.  One process of a sweep calls it (MPI rank 0): the others share
/// its folder under its lock, and each variant's folder is locked by the rank that runs it.
RunOutcome open_sweep_outdir(const Sweep& sw, const SweepOptions& opt, std::string& message);

/// Runs variant index of sw into opt.outdir/<name> (opt.outdir must exist); with resume,
/// continues it from its checkpoint, skips it when it finished (ok or failed) and runs it
/// afresh when it never reached a checkpoint.  The run's own log goes to run_log.  Never
/// throws: a failure is the row's status, exit code and error.
SweepRow run_variant(const Sweep& sw, std::size_t index, const SweepOptions& opt, std::ostream& run_log);

/// The row of a variant from its folder: summary.json, observables.csv and the final snapshot.
SweepRow measure_variant(const Sweep& sw, std::size_t index, const std::string& dir);

/// A row as one line of JSON (NaN as null; doubles round-trip exactly), and back.
std::string row_to_json(const SweepRow& r);
SweepRow row_from_json(const std::string& text);

/// A row for every variant with only its name and values (status pending).
std::vector<SweepRow> pending_rows(const Sweep& sw);

/// Writes opt.outdir/sweep.csv and sweep.json (each to a temporary name, then renamed).
void write_sweep_table(const Sweep& sw, const std::vector<SweepRow>& rows, const SweepOptions& opt, int ranks);

/// The sweep's outcome: ok when every variant is ok, interrupted when one was interrupted or
/// not run, else io when one met an I/O fault (--resume runs it again), else numerical (some
/// variant failed).
RunOutcome sweep_outcome(const std::vector<SweepRow>& rows);

/// The number sweep.csv and sweep.json record in a row's exit_code column: the exit code of
/// `magbeads run` for the outcome (kOutcomes, sim/model/outcome.hpp), -1 for a variant not run.
int recorded_exit_code(const std::optional<RunOutcome>& outcome);

}  // namespace magbeads::sim
