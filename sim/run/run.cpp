#include "sim/run/run.hpp"
#include <array>

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sim/analysis/observables.hpp"
#include "sim/init/init.hpp"
#include "sim/io/checkpoint.hpp"
#include "sim/io/scene.hpp"
#include "sim/physics/stability.hpp"
#include "sim/run/run_analysis.hpp"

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

void write_file_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write " + tmp);
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t k = ::write(fd, text.data() + done, text.size() - done);
    if (k < 0) {
      ::close(fd);
      throw std::runtime_error("write failed: " + tmp);
    }
    done += static_cast<std::size_t>(k);
  }
  ::fsync(fd);
  ::close(fd);
  fs::rename(tmp, path);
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

std::string check_outdir(const std::string& outdir, bool force) {
  std::error_code ec;
  if (!fs::exists(outdir, ec)) return "";
  if (!fs::is_directory(outdir, ec)) return "output folder " + outdir + " exists and is not a folder";
  if (!force && !fs::is_empty(outdir, ec))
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
};

bool slurp(const std::string& path, std::string& text) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  std::ostringstream ss;
  ss << f.rdbuf();
  text = ss.str();
  return true;
}

// --resume continues only the same scene's run: false (reported on log) when the folder holds
// no run or one of another scene.
bool same_scene(const Params& p, const RunOptions& opt, std::ostream& log) {
  std::string saved;
  if (!slurp((fs::path(opt.outdir) / "scene.resolved.yaml").string(), saved)) {
    log << "magbeads: --resume: " << opt.outdir << " holds no run (no scene.resolved.yaml)\n";
    return false;
  }
  // The physics and the outputs must be the run's; the thread count changes neither (runs
  // are bit-identical on any number of threads), so --threads may differ.
  if (const auto diff = resolved_differences(saved, resolved_yaml(p), {"run.threads"}); !diff.empty()) {
    log << "magbeads: --resume: the scene differs from the one " << opt.outdir
        << " was run with (scene.resolved.yaml):";
    for (std::size_t k = 0; k < diff.size(); ++k)
      log << (k ? ";" : "") << " " << diff[k].key << " is " << diff[k].b << " here, " << diff[k].a << " in the run";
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
  std::string bytes;
  if (!slurp(files.ckpt, bytes)) {
    log << "magbeads: --resume: cannot read " << files.ckpt << "\n";
    return false;
  }
  try {
    decode_checkpoint(bytes, files.ckpt, start.state, start.cursor);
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
  Run(const Params& p, const RunOptions& opt, std::ostream& log, Start start)
      : p_(p),
        opt_(opt),
        log_(log),
        files_(opt.outdir),
        cursor_(std::move(start.cursor)),
        w_(p, std::move(start.state)),
        analysis_(p),
        dt_(p.run.dt),
        nsteps_(std::llround(p.run.duration / dt_)),
        obs_every_(std::max<std::int64_t>(1, std::llround(p.output.observables_interval / dt_))),
        snap_every_(steps_every(p.output.snapshot_interval, dt_)),
        ckpt_every_(steps_every(p.output.checkpoint_interval, dt_)),
        margins_(stability_margins(p)) {}

  // The whole run.
  RunOutcome execute() {
    if (!resume_analysis() || !open_folder()) return RunOutcome::bad_input;
    open_observables();
    announce();
    if (!opt_.resume) first_outputs();
    step_loop();
    finish_outputs();
    write_summary();
    report();
    return outcome_;
  }

 private:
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
  void film();
  void checkpoint();
  void finish_outputs();
  void write_summary();
  void report();

  const Params& p_;
  const RunOptions& opt_;
  std::ostream& log_;
  const RunPaths files_;
  const RunCursor cursor_;  // the checkpoint resumed from (empty for a fresh run)
  World w_;
  RunAnalysis analysis_;  // the scene's analysis: observables, sampled on their own cadence
  RunHooks hooks_;
  // Cadences [steps]; 0: never.
  const double dt_;
  const std::int64_t nsteps_, obs_every_, snap_every_, ckpt_every_;
  const Margins margins_;
  std::ofstream csv_;                    // observables.csv.part
  std::vector<Observables> rows_;        // every observables row so far
  int snap_index_ = 0;                   // the next snapshot's number
  std::size_t structure_rows_sent_ = 0;  // structural samples given to hooks_.row
  std::int64_t first_step_ = 0;          // the step this process started from (0, or the checkpoint's on --resume)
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

// The output folder with snapshots/, the filming hooks and, for a fresh run,
// scene.resolved.yaml.  False (reported on log) when the folder or the views cannot be made.
bool Run::open_folder() {
  std::error_code ec;
  const bool created = !fs::exists(opt_.outdir, ec);
  fs::create_directories(files_.out / "snapshots", ec);
  if (ec) {
    log_ << "magbeads: cannot create " << opt_.outdir << ": " << ec.message() << "\n";
    return false;
  }
  hooks_ = opt_.hooks;
  if ((!p_.output.views.empty() || !p_.output.films.empty()) && opt_.make_hooks) {
    try {
      hooks_ = opt_.make_hooks(opt_.outdir);
      if (opt_.resume && hooks_.resume) hooks_.resume(cursor_.film);
    } catch (const std::exception& e) {
      log_ << "magbeads: cannot film the scene's views and films: " << e.what() << "\n";
      if (created) fs::remove_all(files_.out, ec);
      return false;
    }
  }
  if (!opt_.resume) write_file_atomic((files_.out / "scene.resolved.yaml").string(), resolved_yaml(p_));
  return true;
}

// observables.csv grows as the run goes, under a temporary name until the end.  A resumed
// run cuts it back to the rows the checkpoint had seen, and takes their times and energies.
void Run::open_observables() {
  if (opt_.resume) {
    if (!fs::exists(files_.csv_part))
      fs::rename(files_.csv_final, files_.csv_part);  // an interrupted run had finalised it
    fs::resize_file(files_.csv_part, static_cast<std::uintmax_t>(cursor_.csv_bytes));
  }
  csv_.open(files_.csv_part, opt_.resume ? std::ios::app : std::ios::trunc);
  if (!opt_.resume) csv_ << csv_header() << "\n";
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
  first_step_ = w_.steps();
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
  csv_ << row << "\n";
  if (hooks_.row) {
    static const std::string header = csv_header();
    hooks_.row(header, row);
  }
}

void Run::snapshot(const std::string& name) {
  write_xyz((files_.out / "snapshots" / name).string(), take_snapshot(w_, p_.output.snapshot_forces));
}

void Run::film() {
  if (!hooks_.frame || !hooks_.next_frame_time) return;
  if (hooks_.next_frame_time() <= w_.time() + 0.5 * dt_) hooks_.frame(take_snapshot(w_, false));
}

// A checkpoint holds the state after the last step and every output written up to it.
void Run::checkpoint() {
  csv_.flush();
  RunCursor c;
  c.csv_bytes = static_cast<std::int64_t>(fs::file_size(files_.csv_part));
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
}

// Final outputs, also after a failure or an interruption: nothing is lost.
void Run::finish_outputs() {
  // Movie segments stay next to a checkpoint that stays (failed or interrupted runs), for --resume.
  const bool ckpt_stays = outcome_ != RunOutcome::ok && fs::exists(files_.ckpt);
  if (hooks_.finish) hooks_.finish(ckpt_stays);
  if (outcome_ == RunOutcome::ok && (rows_.empty() || rows_.back().t < w_.time())) observe();
  csv_.close();
  std::error_code ec;
  fs::rename(files_.csv_part, files_.csv_final, ec);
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
    std::string films;
    for (const auto& v : p_.output.views) {
      if (v.mp4) films += ", " + v.name + ".mp4";
      if (v.png) films += ", " + v.name + "/";
    }
    for (const auto& f : p_.output.films) {
      if (f.mp4) films += ", " + f.name + ".mp4";
      if (f.png) films += ", " + f.name + "/";
    }
    log_ << "magbeads: done in " << std::fixed << std::setprecision(1) << wall_ << " s; outputs in " << opt_.outdir
         << " (observables.csv, snapshots/, summary.json, scene.resolved.yaml" << films << ")\n";
  }
}

}  // namespace

RunOutcome run_scene(const Params& p, const RunOptions& opt, std::ostream& log) {
  // Everything that can fail on bad input happens before a file is written.
  Start start;
  if (!(opt.resume ? resume_start(p, opt, log, start) : fresh_start(p, opt, log, start))) return RunOutcome::bad_input;
  Run run(p, opt, log, std::move(start));
  return run.execute();
}

}  // namespace magbeads::sim
