#include "sim/run/run.hpp"
#include <algorithm>

#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "sim/analysis/observables.hpp"
#include "sim/init/init.hpp"
#include "sim/io/checkpoint.hpp"
#include "sim/io/scene.hpp"
#include "sim/physics/stability.hpp"
#include "sim/run/folder_lock.hpp"
#include "sim/run/run_analysis.hpp"
#include "sim/run/vtk_output.hpp"

namespace magbeads::sim {

namespace fs = std::filesystem;

namespace {
std::atomic<bool> g_stop{false};

nlohmann::json observables_json(const Observables& o) {
  return {{"t_s", o.t},
          {"B_T", o.b},
          {"E_k_J", o.e_k},
          {"E_m_J", o.e_m},
          {"epsilon", o.epsilon},
          {"ke_trans_J", o.ke_trans},
          {"ke_rot_J", o.ke_rot},
          {"u_magnetic_J", o.u_magnetic},
          {"contacts", o.contacts},
          {"wall_contacts", o.wall_contacts},
          {"max_overlap_over_a", o.max_overlap}};
}
}  // namespace

void request_stop() { g_stop = true; }

namespace {
// The views of a resolved scene, each as its (key, value) pairs in file order: resolved_yaml()
// writes them under "  views:", a view's first key as "    - key: value", the others as
// "      key: value".
std::vector<std::vector<std::pair<std::string, std::string>>> resolved_views(const std::string& text) {
  std::vector<std::vector<std::pair<std::string, std::string>>> views;
  std::istringstream in(text);
  std::string line;
  bool inside = false;
  while (std::getline(in, line)) {
    if (line.rfind("  views:", 0) == 0) {
      inside = true;
      continue;
    }
    if (!inside) continue;
    if (line.rfind("    - ", 0) == 0) {
      views.emplace_back();
    } else if (line.rfind("      ", 0) != 0 || views.empty()) {
      inside = false;  // the next key of output:, or the next section
      continue;
    }
    const std::size_t b = line.find_first_not_of(" -"), c = line.find(':', b);
    if (b == std::string::npos || c == std::string::npos) continue;
    const std::size_t v = line.find_first_not_of(' ', c + 1);
    views.back().emplace_back(line.substr(b, c - b), v == std::string::npos ? "" : line.substr(v));
  }
  return views;
}

// One view key's difference as resume_differences() words it ("absent" for a missing view or key).
void view_differences(const std::string& saved, const std::string& here, std::vector<std::string>& out) {
  const auto va = resolved_views(saved), vb = resolved_views(here);
  auto value_of = [](const std::vector<std::pair<std::string, std::string>>& kv, const std::string& key) {
    for (const auto& [k, v] : kv)
      if (k == key) return v;
    return std::string("absent");
  };
  for (std::size_t i = 0; i < std::max(va.size(), vb.size()); ++i) {
    const std::string at = "output.views[" + std::to_string(i) + "]";
    if (i >= va.size() || i >= vb.size()) {
      const auto& v = i < va.size() ? va[i] : vb[i];
      const std::string name = v.empty() ? "" : " (" + v.front().first + ": " + v.front().second + ")";
      out.push_back(at + " is " + (i < vb.size() ? "a view" + name : std::string("absent")) + " here, " +
                    (i < va.size() ? "a view" + name : std::string("absent")) + " in the run");
      continue;
    }
    std::vector<std::string> keys;
    for (const auto* v : {&va[i], &vb[i]})
      for (const auto& kv : *v)
        if (std::find(keys.begin(), keys.end(), kv.first) == keys.end()) keys.push_back(kv.first);
    for (const std::string& k : keys) {
      const std::string a = value_of(va[i], k), b = value_of(vb[i], k);
      if (a != b) out.push_back(at + "." + k + " is " + b + " here, " + a + " in the run");
    }
  }
}

// Output keys added to the scene format after runs were made without them, each with the value
// that means what such a run did: write nothing more (no VTK series, no film). A run folder whose
// scene.resolved.yaml lacks one of them is read as having that value, so that a run made before
// the key existed is resumed or reused when everything it did is what this scene asks for; any
// other value here is a difference like any other.
constexpr std::pair<const char*, const char*> kAddedOutputKeys[] = {{"output.vtk", "false"}, {"output.films", "[]"}};

bool absent_means_this(const ResolvedDifference& d) {
  if (d.a != "absent") return false;
  for (const auto& [key, value] : kAddedOutputKeys)
    if (d.key == key) return d.b == value;
  return false;
}
}  // namespace

std::vector<std::string> resume_differences(const std::string& saved, const std::string& here) {
  std::vector<std::string> out;
  for (const auto& d : resolved_differences(saved, here, {"run.threads"})) {
    if (absent_means_this(d)) continue;
    if (d.key == "output.views")
      view_differences(saved, here, out);
    else
      out.push_back(d.key + " is " + d.b + " here, " + d.a + " in the run");
  }
  return out;
}

Snapshot take_snapshot(const World& w, bool with_forces) {
  const Model& p = w.model();
  const State& s = w.state();
  Snapshot snap;
  snap.time = s.t;
  snap.b = w.field(s.t);
  snap.z_cell = w.cell(s.t).z;
  snap.lx = p.cell.lx;
  snap.ly = p.cell.ly;
  snap.h = p.cell.h;
  snap.diameter = p.bead.diameter;
  snap.periodic = p.cell.periodic;
  const std::size_t n = s.size();
  snap.pos.resize(n);
  snap.vel.resize(n);
  snap.omega.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    snap.pos[i] = {s.x[i], s.y[i], s.z[i]};
    snap.vel[i] = {s.vx[i], s.vy[i], s.vz[i]};
    snap.omega[i] = {s.wx[i], s.wy[i], s.wz[i]};
  }
  if (with_forces) {
    snap.force.resize(n);
    // With multiple time stepping f* holds the forces of every step, ff* the far part and nf*
    // the near part (when applied as an impulse) of their last evaluations: the sum is the
    // total force the integrator works with.
    const bool far = s.ffx.size() == n, near = s.nfx.size() == n;
    for (std::size_t i = 0; i < n; ++i)
      snap.force[i] = {s.fx[i] + (far ? s.ffx[i] : 0.0) + (near ? s.nfx[i] : 0.0),
                       s.fy[i] + (far ? s.ffy[i] : 0.0) + (near ? s.nfy[i] : 0.0),
                       s.fz[i] + (far ? s.ffz[i] : 0.0) + (near ? s.nfz[i] : 0.0)};
  }
  return snap;
}

namespace {
// Whether a folder holds anything but its lock file (the file a refused or finished run leaves).
bool holds_files(const std::string& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().filename() != lock_file_name) return true;
  return false;
}
}  // namespace

std::string check_outdir(const std::string& outdir, bool force) {
  std::error_code ec;
  if (!fs::exists(outdir, ec)) return "";
  if (!fs::is_directory(outdir, ec)) return "output folder " + outdir + " exists and is not a folder";
  if (!force && holds_files(outdir))
    return "output folder " + outdir +
           " already holds files (an earlier run?); choose another -o, or pass --force to write into it";
  return "";
}

namespace {

// The files of a run in its output folder.
struct RunPaths {
  explicit RunPaths(const std::string& outdir)
      : out(outdir),
        csv_final((out / "observables.csv").string()),
        csv_part(csv_final + ".part"),
        ckpt((out / "checkpoint.bin").string()) {}
  fs::path out;
  std::string csv_final;  ///< observables.csv, once the run has ended
  std::string csv_part;   ///< observables.csv.part, while it runs
  std::string ckpt;       ///< checkpoint.bin
};

// Where the steps start: a fresh initial state, or a checkpoint's state and cursor.
struct Start {
  State state;
  RunCursor cursor;
  bool created = false;  // this process made the output folder (removed again if filming cannot start)
};

// rename(2) and truncate(2), their failures as IoError.
void rename_file(const std::string& from, const std::string& to) {
  if (::rename(from.c_str(), to.c_str()) != 0) throw IoError("rename", from, errno, to);
}
void truncate_file(const std::string& path, std::int64_t bytes) {
  if (::truncate(path.c_str(), static_cast<off_t>(bytes)) != 0) throw IoError("truncate", path, errno);
}
std::int64_t file_size(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw IoError("stat", path, errno);
  return static_cast<std::int64_t>(st.st_size);
}

// --resume continues only the same scene's run: false (reported on log) when the folder holds
// no run or one of another scene.
bool same_scene(const Params& p, const RunOptions& opt, std::ostream& log) {
  std::string saved;
  try {
    saved = read_file((fs::path(opt.outdir) / "scene.resolved.yaml").string());
  } catch (const IoError& e) {
    if (e.err == ENOENT || e.err == ENOTDIR)
      log << "magbeads: --resume: " << opt.outdir << " holds no run (no scene.resolved.yaml)\n";
    else
      log << "magbeads: --resume: " << e.what() << "\n";
    return false;
  }
  // The physics and the outputs must be the run's; the thread count changes neither (runs
  // are bit-identical on any number of threads), so --threads may differ.
  if (const auto diff = resume_differences(saved, resolved_yaml(p)); !diff.empty()) {
    log << "magbeads: --resume: the scene differs from the one " << opt.outdir
        << " was run with (scene.resolved.yaml):";
    for (std::size_t k = 0; k < diff.size(); ++k) log << (k ? ";" : "") << " " << diff[k];
    log << "; resume with that scene\n";
    return false;
  }
  return true;
}

// The start of a resumed run: the same scene's unfinished run, from an intact checkpoint.
// False (reported on log) when it cannot continue.
bool resume_start(const Params& p, const RunOptions& opt, std::ostream& log, Start& start) {
  if (!same_scene(p, opt, log)) return false;
  const RunPaths files(opt.outdir);
  if (!fs::exists(files.ckpt)) {
    log << "magbeads: --resume: no checkpoint in " << opt.outdir
        << " (the run is complete, or stopped before its first checkpoint)\n";
    return false;
  }
  if (!fs::exists(files.csv_part) && !fs::exists(files.csv_final)) {
    log << "magbeads: --resume: " << opt.outdir << " has no observables.csv to continue\n";
    return false;
  }
  try {
    read_checkpoint(files.ckpt, start.state, start.cursor);
  } catch (const CheckpointError& e) {
    log << "magbeads: --resume: " << e.what() << "\n";
    return false;
  }
  return true;
}

// The start of a fresh run: a usable output folder and the scene's initial state.  False
// (reported on log) when either fails.
bool fresh_start(const Params& p, const RunOptions& opt, std::ostream& log, Start& start) {
  if (const std::string e = check_outdir(opt.outdir, opt.force); !e.empty()) {
    log << "magbeads: " << e << "\n";
    return false;
  }
  try {
    start.state = make_initial_state(p);
  } catch (const InitError& e) {
    log << "magbeads: " << e.what() << "\n";
    return false;
  }
  return true;
}

// Steps between two outputs of an interval [s]; 0 (never) for interval 0.
std::int64_t steps_every(double interval, double dt) {
  return interval > 0 ? std::max<std::int64_t>(1, std::llround(interval / dt)) : 0;
}

std::string snap_name(int k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "snap_%06d.xyz", k);
  return std::string(buf);
}

// summary.json's "parameters": the scene's physics and numerics.
nlohmann::json parameters_json(const Params& p, const Derived& d, std::size_t n) {
  return {{"N", n},
          {"lx_m", p.cell.lx},
          {"ly_m", p.cell.ly},
          {"h_m", p.cell.h},
          {"sandpaper_thickness_m", p.cell.sandpaper_thickness},
          {"periodic", p.cell.periodic},
          {"frequency_Hz", p.cell.frequency},
          {"gamma", p.cell.gamma},
          {"k_n_N_per_m", p.contact.k_n},
          {"k_t_N_s_per_m", p.contact.k_t},
          {"mu", p.contact.mu},
          {"e_bead", p.contact.e_bead},
          {"e_floor", p.contact.e_floor},
          {"e_lid", p.contact.e_lid},
          {"e_side", p.contact.e_side},
          {"floor_tilt_max_rad", p.contact.floor_tilt_max},
          {"floor_damping", std::array{"normal", "vertical", "relative"}[static_cast<int>(p.contact.floor_damping)]},
          {"wall_mass", std::array{"bead", "pair"}[static_cast<int>(p.contact.wall_mass)]},
          {"floor_tilt", std::array{"cap", "angle"}[static_cast<int>(p.contact.floor_tilt)]},
          {"gamma_n_kg_per_s", p.contact.gamma_n},
          {"lid_friction", p.contact.lid_friction},
          {"chi", p.magnetic.chi},
          {"cutoff_m", p.magnetic.cutoff},
          {"B_max_T", d.b_max},
          {"dt_s", p.run.dt},
          {"duration_s", p.run.duration},
          {"seed", p.run.seed},
          {"skin_m", p.neighbour.skin},
          {"far_skin_m", p.neighbour.far_skin},
          {"neighbour_sort", p.neighbour.sort}};
}

// summary.json's "derived": the quantities derive() makes of the scene.
nlohmann::json derived_json(const Derived& d, double dt) {
  return {{"mass_kg", d.mass},
          {"inertia_kg_m2", d.inertia},
          {"amplitude_m", d.amplitude},
          {"gamma_n_bead_kg_per_s", d.gamma_bead},
          {"gamma_n_floor_kg_per_s", d.gamma_floor},
          {"gamma_n_lid_kg_per_s", d.gamma_lid},
          {"gamma_n_side_kg_per_s", d.gamma_side},
          {"contact_time_bead_s", d.contact_time_bead},
          {"contact_time_wall_s", d.contact_time_wall},
          {"dipole_moment_at_B_max_A_m2", d.moment_per_tesla * d.b_max},
          {"steps_per_contact", d.contact_time_bead / dt},
          {"dipole_list_skin_m", d.far_skin}};
}

// summary.json's "stability": every margin, the largest stable dt and the energy bound.
nlohmann::json stability_json(const Margins& margins, const Params& p) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& m : margins.items)
    j[m.name] = {{"tau", m.tau}, {"steps", m.steps}, {"need", m.need}, {"ok", m.ok()}};
  j["max_stable_dt_s"] = margins.max_stable_dt;
  j["kinetic_energy_bound_J"] = kinetic_energy_bound(p, p.init.speed);
  return j;
}

// One run, from its start to summary.json: the state its steps share.
class Run {
 public:
  Run(const Params& p, const RunOptions& opt, std::ostream& log, std::string* why, Start start)
      : p_(p),
        opt_(opt),
        log_(log),
        why_(why),
        files_(opt.outdir),
        created_(start.created),
        cursor_(std::move(start.cursor)),
        w_(p, std::move(start.state)),
        analysis_(p),
        dt_(p.run.dt),
        nsteps_(std::llround(p.run.duration / dt_)),
        obs_every_(std::max<std::int64_t>(1, std::llround(p.output.observables_interval / dt_))),
        snap_every_(steps_every(p.output.snapshot_interval, dt_)),
        ckpt_every_(steps_every(p.output.checkpoint_interval, dt_)),
        margins_(stability_margins(p)),
        first_step_(w_.steps()),
        checkpoint_t_(opt.resume ? w_.time() : std::numeric_limits<double>::quiet_NaN()) {}

  // The whole run.  A file operation that fails stops it (io_failure()).
  RunOutcome execute() {
    if (!resume_analysis()) return RunOutcome::bad_input;
    try {
      if (!open_folder()) return RunOutcome::bad_input;
      open_observables();
      announce();
      if (!opt_.resume) first_outputs();
      step_loop();
      finish_outputs();
      write_summary();
    } catch (const IoError& e) {
      return io_failure(e.what(), e.remedy());
    } catch (const fs::filesystem_error& e) {
      return io_failure(e.what(), IoError("", "", e.code().value()).remedy());
    }
    report();
    return outcome_;
  }

 private:
  RunOutcome io_failure(const std::string& what, const std::string& remedy);
  std::string what_is_safe(const std::string& remedy) const;
  bool resume_analysis();
  bool open_folder();
  void open_observables();
  void announce();
  void first_outputs();
  std::int64_t next_event(std::int64_t k);
  void step_loop();
  void outputs_after(std::int64_t k);
  bool checkpoint_due(std::int64_t k, std::chrono::steady_clock::time_point last) const;
  double elapsed() const;
  void progress(std::int64_t steps, bool final);
  void observe();
  void replay_rows();
  void send_structure_rows();
  void snapshot(const std::string& name);
  void open_vtk();
  void film();
  void checkpoint();
  void finish_outputs();
  void write_summary();
  void report();

  const Params& p_;
  const RunOptions& opt_;
  std::ostream& log_;
  std::string* why_;  // the reason of an I/O fault, for the caller (may be null)
  const RunPaths files_;
  const bool created_;      // this process made the output folder
  const RunCursor cursor_;  // the checkpoint resumed from (empty for a fresh run)
  World w_;
  RunAnalysis analysis_;  // the scene's analysis: observables, sampled on their own cadence
  RunHooks hooks_;
  std::optional<VtkSeries> vtk_;  // output.vtk: the snapshots as a VTK series in vtk/
  // Cadences [steps]; 0: never.
  const double dt_;
  const std::int64_t nsteps_, obs_every_, snap_every_, ckpt_every_;
  const Margins margins_;
  AppendFile csv_;                       // observables.csv.part
  std::vector<Observables> rows_;        // every observables row so far
  int snap_index_ = 0;                   // the next snapshot's number
  std::size_t structure_rows_sent_ = 0;  // structural samples given to hooks_.row
  std::int64_t first_step_;              // the step this process started from (0, or the checkpoint's on --resume)
  double checkpoint_t_;                  // simulated time of the last checkpoint on disk [s]; NaN before the first
  StepStatus status_;
  RunOutcome outcome_ = RunOutcome::ok;
  double wall_ = 0.0;                            // wall-clock time of the steps [s]
  std::chrono::steady_clock::time_point start_;  // when the steps began
};

// On --resume, the samples taken before the checkpoint, so that histograms and PDFs continue
// exactly.
bool Run::resume_analysis() {
  if (!opt_.resume || !analysis_.enabled()) return true;
  try {
    analysis_.load_state(cursor_.analysis, files_.ckpt);
  } catch (const CheckpointError& e) {
    log_ << "magbeads: --resume: " << e.what() << "\n";
    return false;
  }
  return true;
}

// An I/O fault: the run stops where it is, says what failed and what is safe, and keeps what
// --resume needs (the last checkpoint, observables.csv.part, the movie segments).  The writer
// that failed has removed its temporary file.
RunOutcome Run::io_failure(const std::string& what, const std::string& remedy) {
  csv_.abandon();
  progress(w_.steps() - first_step_, true);
  if (hooks_.finish) {
    try {
      hooks_.finish(true);  // segments stay for --resume
    } catch (const std::exception& e) {
      log_ << "magbeads: the movies so far could not be joined: " << e.what() << "\n";
    }
  }
  const std::string why = what + "; " + what_is_safe(remedy);
  log_ << "magbeads: " << why << "\n";
  if (why_) *why_ = why;
  return RunOutcome::io;
}

// Which checkpoint survives an I/O fault, and what the user does then.
std::string Run::what_is_safe(const std::string& remedy) const {
  std::error_code ec;
  if (!fs::is_directory(files_.out, ec))
    return "the output folder " + opt_.outdir +
           " is gone, and its checkpoint with it: nothing is left to resume; run the scene again";
  std::ostringstream m;
  if (std::isfinite(checkpoint_t_) && fs::exists(files_.ckpt, ec))
    m << "the last checkpoint, t = " << checkpoint_t_ << " s, is intact (" << files_.ckpt
      << "); resume with --resume once " << remedy;
  else
    m << "no checkpoint was written yet, so there is nothing to resume; run the scene again (--force into "
      << opt_.outdir << ") once " << remedy;
  return m.str();
}

// The output folder with snapshots/, the filming hooks, for a fresh run scene.resolved.yaml,
// and vtk/ with output.vtk.  False (reported on log) when the folder or the views cannot be made.
bool Run::open_folder() {
  std::error_code ec;
  fs::create_directories(files_.out / "snapshots", ec);
  if (ec) throw IoError("create the folder", (files_.out / "snapshots").string(), ec.value());
  hooks_ = opt_.hooks;
  if ((!p_.output.views.empty() || !p_.output.films.empty()) && opt_.make_hooks) {
    try {
      hooks_ = opt_.make_hooks(opt_.outdir);
      if (opt_.resume && hooks_.resume) hooks_.resume(cursor_.film);
    } catch (const std::exception& e) {
      log_ << "magbeads: cannot film the scene's views and films: " << e.what() << "\n";
      if (created_) fs::remove_all(files_.out, ec);
      return false;
    }
  }
  if (!opt_.resume) write_file_atomic((files_.out / "scene.resolved.yaml").string(), resolved_yaml(p_));
  if (p_.output.vtk) open_vtk();
  return true;
}

// observables.csv grows as the run goes, under a temporary name until the end.  A resumed
// run cuts it back to the rows the checkpoint had seen, and takes their times and energies.
void Run::open_observables() {
  if (opt_.resume) {
    if (!fs::exists(files_.csv_part))
      rename_file(files_.csv_final, files_.csv_part);  // an interrupted run had finalised it
    truncate_file(files_.csv_part, cursor_.csv_bytes);
  }
  csv_.open(files_.csv_part, !opt_.resume);
  if (!opt_.resume) csv_.append(csv_header() + "\n");
  for (std::size_t k = 0; k < cursor_.row_t.size(); ++k) {
    Observables o;
    o.t = cursor_.row_t[k];
    o.e_k = cursor_.row_ek[k];
    o.e_m = cursor_.row_em[k];
    rows_.push_back(o);
  }
  snap_index_ = cursor_.snapshots;
  replay_rows();
}

// On --resume, the rows before the checkpoint to the films' charts: observables.csv as cut
// back, and the structural samples the checkpoint carried.
void Run::replay_rows() {
  if (!opt_.resume || !hooks_.row) return;
  std::ifstream in(files_.csv_part);
  std::string header, line;
  if (std::getline(in, header))
    while (std::getline(in, line)) hooks_.row(header, line);
  structure_rows_sent_ = 0;
  send_structure_rows();
}

// The structural samples not yet given to the films' charts.
void Run::send_structure_rows() {
  if (!hooks_.row || !p_.analysis.structure) return;
  const auto& rows = analysis_.structure();
  if (structure_rows_sent_ >= rows.size()) return;
  static const std::string header = RunAnalysis::structure_csv_header();
  for (; structure_rows_sent_ < rows.size(); ++structure_rows_sent_)
    hooks_.row(header, RunAnalysis::structure_csv_row(rows[structure_rows_sent_], p_.bead.diameter));
}

// What runs, and its stability margins.
void Run::announce() {
  log_ << "magbeads: " << (opt_.resume ? "resuming " : "running ")
       << (opt_.scene_path.empty() ? "scene" : opt_.scene_path) << ": N = " << w_.size() << ", " << nsteps_
       << " steps of " << dt_ << " s on " << w_.threads() << " thread(s)";
  if (opt_.resume) log_ << ", from step " << w_.steps();
  log_ << "\n";
  log_ << "magbeads: stability: " << summarize_margins(margins_) << "\n";
  if (!margins_.stable())
    log_
        << "magbeads: warning: running with margins that are not met (--allow-unstable); `magbeads check` lists them\n";
}

// The outputs of the initial state (a fresh run).
void Run::first_outputs() {
  observe();
  if (snap_every_) snapshot(snap_name(snap_index_++));
  if (analysis_.enabled()) analysis_.sample(w_, 0);
  send_structure_rows();
  film();
}

// The steps run in stretches up to the next step at which anything is due (an observables
// row, an analysis sample, a snapshot, a movie frame, a step checkpoint; at most 100 steps, so
// that a stop signal, the wall-clock checkpoint and the progress line are seen within a
// millisecond of simulated time): World::advance() runs a stretch in one parallel region.
// Every output is written at the step it was before, when each step was taken alone.
std::int64_t Run::next_event(std::int64_t k) {
  std::int64_t next = std::min<std::int64_t>(nsteps_, k + 100);
  auto upto = [&](std::int64_t every) {
    if (every > 0) next = std::min(next, (k / every + 1) * every);
  };
  upto(obs_every_);
  upto(snap_every_);
  upto(ckpt_every_);
  if (analysis_.enabled()) next = std::min(next, analysis_.next_due(k));
  if (hooks_.frame && hooks_.next_frame_time) {
    // film() takes a frame after the first step k with next_frame_time() <= k dt + dt / 2;
    // the floor below is never after it (one step early at worst: film() then waits).
    const double v = std::floor((hooks_.next_frame_time() - 0.5 * dt_) / dt_);
    if (v < static_cast<double>(next)) next = std::max(k + 1, static_cast<std::int64_t>(v));
  }
  return std::max(next, k + 1);
}

// Steps to the end, a numerical failure or a stop signal, with the outputs due on the way.
void Run::step_loop() {
  auto last_ckpt = std::chrono::steady_clock::now();
  start_ = std::chrono::steady_clock::now();
  g_stop = false;
  for (std::int64_t k = w_.steps(); k < nsteps_;) {
    status_ = w_.advance(next_event(k) - k);
    k = w_.steps();
    if (!status_.ok()) {
      outcome_ = RunOutcome::numerical;
      break;
    }
    outputs_after(k);
    if (k < nsteps_ && checkpoint_due(k, last_ckpt)) {
      checkpoint();
      last_ckpt = std::chrono::steady_clock::now();
    }
    progress(k - first_step_, false);
    if (g_stop) {
      outcome_ = RunOutcome::interrupted;
      if (ckpt_every_ || p_.output.checkpoint_wall_interval > 0) checkpoint();  // `--resume` continues from here
      break;
    }
  }
  progress(w_.steps() - first_step_, true);
  wall_ = elapsed();
}

// The outputs due after step k.
void Run::outputs_after(std::int64_t k) {
  if (k % obs_every_ == 0) observe();
  if (analysis_.enabled()) analysis_.sample(w_, k);
  send_structure_rows();
  if (snap_every_ && k % snap_every_ == 0) snapshot(snap_name(snap_index_++));
  film();
}

// A checkpoint is due on its step cadence or on the wall clock.  Checkpoints never change the
// state, so taking them on the wall clock keeps runs deterministic.
bool Run::checkpoint_due(std::int64_t k, std::chrono::steady_clock::time_point last) const {
  const bool wall_due =
      p_.output.checkpoint_wall_interval > 0 &&
      std::chrono::steady_clock::now() - last >= std::chrono::duration<double>(p_.output.checkpoint_wall_interval);
  return (ckpt_every_ && k % ckpt_every_ == 0) || wall_due;
}

// Wall-clock seconds since the steps began.
double Run::elapsed() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

// Where the run stands, to opt.progress.
void Run::progress(std::int64_t steps, bool final) {
  if (opt_.progress) opt_.progress({w_.time(), p_.run.duration, steps, elapsed(), final});
}

void Run::observe() {
  rows_.push_back(measure(w_, p_.output.central_fraction));
  const std::string row = csv_row(rows_.back());
  csv_.append(row + "\n");
  if (hooks_.row) {
    static const std::string header = csv_header();
    hooks_.row(header, row);
  }
}

void Run::snapshot(const std::string& name) {
  const Snapshot snap = take_snapshot(w_, p_.output.snapshot_forces);
  write_xyz((files_.out / "snapshots" / name).string(), snap);
  if (vtk_) vtk_->add(vtk_tag(name), snap, floor_normals(w_.state()));
}

// output.vtk: vtk/ with the cell; a resumed run keeps the files its checkpoint had seen.
void Run::open_vtk() {
  fs::create_directories(files_.out / "vtk");
  vtk_.emplace((files_.out / "vtk").string(), p_, p_.analysis.contact_tol);
  vtk_->write_cell();
  if (opt_.resume) vtk_->resume(cursor_.snapshots);
}

void Run::film() {
  if (!hooks_.frame || !hooks_.next_frame_time) return;
  if (hooks_.next_frame_time() <= w_.time() + 0.5 * dt_) hooks_.frame(take_snapshot(w_, false));
}

// A checkpoint holds the state after the last step and every output written up to it.
void Run::checkpoint() {
  csv_.flush();
  RunCursor c;
  c.csv_bytes = file_size(files_.csv_part);
  c.snapshots = snap_index_;
  for (const auto& r : rows_) {
    c.row_t.push_back(r.t);
    c.row_ek.push_back(r.e_k);
    c.row_em.push_back(r.e_m);
  }
  // Movies: the segment filmed since the last checkpoint is closed first, so the checkpoint
  // never points at frames that are not safely on disk.
  if (hooks_.checkpoint) c.film = hooks_.checkpoint();
  if (analysis_.enabled()) c.analysis = analysis_.save_state();
  write_file_atomic(files_.ckpt, encode_checkpoint(w_.state(), c));
  checkpoint_t_ = w_.time();
}

// Final outputs, also after a failure or an interruption: nothing is lost.
void Run::finish_outputs() {
  // Movie segments stay next to a checkpoint that stays (failed or interrupted runs), for --resume.
  const bool ckpt_stays = outcome_ != RunOutcome::ok && fs::exists(files_.ckpt);
  if (hooks_.finish) hooks_.finish(ckpt_stays);
  if (outcome_ == RunOutcome::ok && (rows_.empty() || rows_.back().t < w_.time())) observe();
  csv_.close();
  rename_file(files_.csv_part, files_.csv_final);
  snapshot(outcome_ == RunOutcome::numerical ? "failed.xyz" : "final.xyz");
}

// summary.json (and the analysis files); a finished run's checkpoint goes.
void Run::write_summary() {
  const Derived& d = w_.derived();
  const TimeAverage avg = average_tail(rows_, last_window);
  nlohmann::json j;
  j["scene"] = opt_.scene_path;
  j["status"] = outcome_ == RunOutcome::ok          ? "ok"
                : outcome_ == RunOutcome::numerical ? "numerical failure"
                                                    : "interrupted";
  if (!status_.ok()) j["error"] = status_.message;
  j["parameters"] = parameters_json(p_, d, w_.size());
  j["derived"] = derived_json(d, dt_);
  j["stability"] = stability_json(margins_, p_);
  const std::int64_t steps = w_.steps() - first_step_;
  j["performance"] = {{"wall_time_s", wall_},
                      {"steps", w_.steps()},
                      {"steps_this_session", steps},
                      {"resumed_from_step", first_step_},
                      {"steps_per_s", wall_ > 0 ? steps / wall_ : 0.0},
                      {"threads", w_.threads()},
                      {"neighbour_rebuilds", w_.rebuilds()},
                      {"dipole_list_rebuilds", w_.far_rebuilds()},
                      {"dipole_kernel_calls", w_.dipole_calls()}};
  j["final"] = rows_.empty() ? nlohmann::json() : observables_json(rows_.back());
  j["last_2s"] = {{"E_k_J", avg.e_k}, {"E_m_J", avg.e_m}, {"epsilon", avg.epsilon()}, {"samples", avg.samples}};
  if (analysis_.enabled()) {
    analysis_.write(opt_.outdir);
    j["analysis"] = nlohmann::json::parse(analysis_.summary_json());
  }
  write_file_atomic((files_.out / "summary.json").string(), j.dump(2) + "\n");
  // A finished run needs no checkpoint; a failed or interrupted one keeps its last good one.
  std::error_code ec;
  if (outcome_ == RunOutcome::ok) fs::remove(files_.ckpt, ec);
}

// How the run ended, and where its outputs are.
void Run::report() {
  if (outcome_ == RunOutcome::numerical) {
    log_ << "magbeads: numerical failure: " << status_.message << "\n"
         << "magbeads: outputs up to t = " << w_.time() << " s are in " << opt_.outdir
         << " (snapshots/failed.xyz holds the failing state)\n";
  } else if (outcome_ == RunOutcome::interrupted) {
    log_ << "magbeads: interrupted at t = " << w_.time() << " s; outputs so far are in " << opt_.outdir << "\n";
  } else {
    std::string files;
    for (const std::string& f : analysis_.files()) files += ", " + f;
    for (const auto& v : p_.output.views) {
      if (v.mp4) files += ", " + v.name + ".mp4";
      if (v.png) files += ", " + v.name + "/";
    }
    for (const auto& f : p_.output.films) {
      if (f.mp4) files += ", " + f.name + ".mp4";
      if (f.png) files += ", " + f.name + "/";
    }
    if (vtk_) files += ", vtk/";
    log_ << "magbeads: done in " << std::fixed << std::setprecision(1) << wall_ << " s; outputs in " << opt_.outdir
         << " (observables.csv, snapshots/, summary.json, scene.resolved.yaml" << files << ")\n";
  }
}

}  // namespace

namespace {

// The start of the run in its locked folder.  A folder that another process holds is refused
// before anything in it is read or written: at once when it holds a lock file, else once the
// inputs are checked and the folder is made (and the checks are made again under the lock).
// Everything that can fail on bad input happens before a file is written.  Throws FolderBusy
// and IoError; false (reported on log) on bad input.
bool locked_start(const Params& p, const RunOptions& opt, std::ostream& log, Start& start) {
  const fs::path out(opt.outdir);
  std::error_code ec;
  if (opt.resume) {
    if (has_lock_file(opt.outdir) || fs::exists(out / "scene.resolved.yaml", ec)) lock_folder(opt.outdir);
    return resume_start(p, opt, log, start);
  }
  if (has_lock_file(opt.outdir)) lock_folder(opt.outdir);
  if (!fresh_start(p, opt, log, start)) return false;
  start.created = !fs::exists(out, ec);
  fs::create_directories(out, ec);
  if (ec) throw IoError("create the folder", opt.outdir, ec.value());
  lock_folder(opt.outdir);
  if (const std::string e = check_outdir(opt.outdir, opt.force); !e.empty()) {
    log << "magbeads: " << e << "\n";
    return false;
  }
  return true;
}

}  // namespace

RunOutcome run_scene(const Params& p, const RunOptions& opt, std::ostream& log, std::string* why) {
  Start start;
  auto refused = [&](RunOutcome o, const std::string& message) {
    log << "magbeads: " << message << "\n";
    if (why) *why = message;
    return o;
  };
  try {
    if (!locked_start(p, opt, log, start)) return RunOutcome::bad_input;
  } catch (const FolderBusy& e) {
    return refused(RunOutcome::bad_input, e.what());
  } catch (const IoError& e) {
    return refused(RunOutcome::io, std::string(e.what()) + "; nothing was written: run again once " + e.remedy());
  }
  Run run(p, opt, log, why, std::move(start));
  return run.execute();
}

}  // namespace magbeads::sim
