#include <array>
#include "sim/run/run.hpp"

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

#include "sim/io/checkpoint.hpp"
#include "sim/init/init.hpp"
#include "sim/analysis/observables.hpp"
#include "sim/run/run_analysis.hpp"
#include "sim/io/scene.hpp"
#include "sim/physics/stability.hpp"

namespace magbeads::sim {

namespace fs = std::filesystem;

namespace {
std::atomic<bool> g_stop{false};

std::string fmt_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--";
  const long t = std::lround(s);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}

// Progress: a bar redrawn in place on a terminal, a plain line every 5 s otherwise.
class Progress {
 public:
  Progress(std::ostream& out, double t_end) : out_(out), t_end_(t_end), tty_(isatty(2) == 1) {}
  void update(double t, std::int64_t step, bool final = false) {
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - last_).count();
    if (!final && since < (tty_ ? 0.25 : 5.0)) return;
    const double el = std::chrono::duration<double>(now - start_).count();
    const double rate = el > 0 ? static_cast<double>(step) / el : 0.0;
    const double frac = t_end_ > 0 ? std::min(1.0, t / t_end_) : 1.0;
    const double eta = frac > 0 ? el * (1.0 - frac) / frac : INFINITY;
    std::ostringstream line;
    line << std::fixed << std::setprecision(3) << "t = " << t << " / " << t_end_ << " s  "
         << std::setprecision(0) << rate << " steps/s  ETA " << fmt_duration(eta);
    if (tty_) {
      const int width = 30, fill = static_cast<int>(frac * width);
      out_ << "\r[" << std::string(fill, '#') << std::string(width - fill, '.') << "] "
           << line.str() << "   " << (final ? "\n" : "") << std::flush;
    } else {
      out_ << line.str() << "\n" << std::flush;
    }
    last_ = now;
  }
  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::ostream& out_;
  double t_end_;
  bool tty_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_ = start_;
};

nlohmann::json observables_json(const Observables& o) {
  return {{"t_s", o.t},           {"B_T", o.b},
          {"E_k_J", o.e_k},       {"E_m_J", o.e_m},
          {"epsilon", o.epsilon}, {"ke_trans_J", o.ke_trans},
          {"ke_rot_J", o.ke_rot}, {"u_magnetic_J", o.u_magnetic},
          {"contacts", o.contacts}, {"wall_contacts", o.wall_contacts},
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
  const Params& p = w.params();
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

void print_check(const Params& p, std::ostream& out) {
  const Derived d = derive(p);
  const double dt = p.run.dt;
  const double a = p.bead.diameter;
  const DipoleLaw law = DipoleLaw::make(d.b_max, d.moment_per_tesla, p.magnetic.cutoff);
  const double fmax = 2.0 * law.k / std::pow(a, 4);
  out << std::setprecision(6);
  out << "beads                 N = " << p.init.n << " (init." << (p.init.kind == InitParams::Kind::random ? "random" : p.init.kind == InitParams::Kind::lattice ? "lattice" : p.init.kind == InitParams::Kind::file ? "file" : "idealized") << ")\n";
  out << "area fraction         phi = N pi a^2 / (4 Lx Ly) = "
      << p.init.n * constants::pi * a * a / (4.0 * p.cell.lx * p.cell.ly) << "\n";
  out << "bead mass             m = " << d.mass << " kg, I = " << d.inertia << " kg m^2\n";
  out << "drive                 A = " << d.amplitude << " m (Gamma = " << p.cell.gamma << ", f = " << p.cell.frequency << " Hz)\n";
  out << "effective gap         h - xi = " << p.cell.h - p.cell.sandpaper_thickness << " m = "
      << (p.cell.h - p.cell.sandpaper_thickness) / a << " a\n";
  out << "gamma_n               bead-bead " << d.gamma_bead << " kg/s, floor " << d.gamma_floor
      << ", lid " << d.gamma_lid << ", side " << d.gamma_side << " kg/s (Eq. 4)\n";
  out << "contact time          bead-bead " << d.contact_time_bead << " s, bead-wall " << d.contact_time_wall << " s\n";
  out << "dipole moment         m(B_max = " << d.b_max * 1e4 << " G) = " << d.moment_per_tesla * d.b_max << " A m^2 (Eq. 1)\n";
  out << "stacked-pair force    2K/a^4 = " << fmax << " N at B_max (Eq. 2); static overlap "
      << (fmax + d.mass * p.run.gravity) / p.contact.k_n / a << " a\n";
  const Margins mg = stability_margins(p);
  out << "stability margins (dt = " << dt << " s; sim/physics/stability.hpp, docs/stability.md):\n" << format_margins(mg);
  out << "energy bound          " << kinetic_energy_bound(p) << " J per bead (100 x the plausible "
      << plausible_kinetic_energy(p) << " J): a run stops beyond it (exit 3)\n";
  if (!mg.stable()) out << "UNSTABLE              the margins above marked TOO are not met (--allow-unstable)\n";
  out << "steps                 " << std::llround(p.run.duration / dt) << " for " << p.run.duration << " s\n";
}

int run_scene(const Params& p, const RunOptions& opt, std::ostream& log) {
  const fs::path out(opt.outdir);
  const std::string csv_final = (out / "observables.csv").string();
  const std::string csv_part = csv_final + ".part";
  const std::string ckpt_path = (out / "checkpoint.bin").string();

  // Everything that can fail on bad input happens before a file is written.
  State s0;
  RunCursor cursor;
  if (opt.resume) {
    // Continue only the same scene's unfinished run, from an intact checkpoint.
    auto slurp = [](const std::string& path, std::string& text) {
      std::ifstream f(path, std::ios::binary);
      if (!f) return false;
      std::ostringstream ss;
      ss << f.rdbuf();
      text = ss.str();
      return true;
    };
    std::string saved, bytes;
    if (!slurp((out / "scene.resolved.yaml").string(), saved)) {
      log << "magbeads: --resume: " << opt.outdir << " holds no run (no scene.resolved.yaml)\n";
      return exit_bad_input;
    }
    // The physics and the outputs must be the run's; the thread count changes neither (runs
    // are bit-identical on any number of threads), so --threads may differ.
    if (const auto diff = resolved_differences(saved, resolved_yaml(p), {"run.threads"}); !diff.empty()) {
      log << "magbeads: --resume: the scene differs from the one " << opt.outdir
          << " was run with (scene.resolved.yaml):";
      for (std::size_t k = 0; k < diff.size(); ++k)
        log << (k ? ";" : "") << " " << diff[k].key << " is " << diff[k].b << " here, " << diff[k].a << " in the run";
      log << "; resume with that scene\n";
      return exit_bad_input;
    }
    if (!fs::exists(ckpt_path)) {
      log << "magbeads: --resume: no checkpoint in " << opt.outdir
          << " (the run is complete, or stopped before its first checkpoint)\n";
      return exit_bad_input;
    }
    if (!fs::exists(csv_part) && !fs::exists(csv_final)) {
      log << "magbeads: --resume: " << opt.outdir << " has no observables.csv to continue\n";
      return exit_bad_input;
    }
    if (!slurp(ckpt_path, bytes)) {
      log << "magbeads: --resume: cannot read " << ckpt_path << "\n";
      return exit_bad_input;
    }
    try {
      decode_checkpoint(bytes, ckpt_path, s0, cursor);
    } catch (const CheckpointError& e) {
      log << "magbeads: --resume: " << e.what() << "\n";
      return exit_bad_input;
    }
  } else {
    if (const std::string e = check_outdir(opt.outdir, opt.force); !e.empty()) {
      log << "magbeads: " << e << "\n";
      return exit_bad_input;
    }
    try {
      s0 = make_initial_state(p);
    } catch (const InitError& e) {
      log << "magbeads: " << e.what() << "\n";
      return exit_bad_input;
    }
  }
  World w(p, std::move(s0));
  RunAnalysis analysis(p);  // the scene's analysis: observables, sampled on their own cadence
  if (opt.resume && analysis.enabled()) {
    // The samples taken before the checkpoint, so that histograms and PDFs continue exactly.
    try {
      analysis.load_state(cursor.analysis, ckpt_path);
    } catch (const CheckpointError& e) {
      log << "magbeads: --resume: " << e.what() << "\n";
      return exit_bad_input;
    }
  }

  std::error_code ec;
  const bool created = !fs::exists(opt.outdir, ec);
  fs::create_directories(out / "snapshots", ec);
  if (ec) {
    log << "magbeads: cannot create " << opt.outdir << ": " << ec.message() << "\n";
    return exit_bad_input;
  }
  RunHooks hooks = opt.hooks;
  if (!p.output.views.empty() && opt.make_hooks) {
    try {
      hooks = opt.make_hooks(opt.outdir);
      if (opt.resume && hooks.resume) hooks.resume(cursor.film);
    } catch (const std::exception& e) {
      log << "magbeads: cannot film the scene's views: " << e.what() << "\n";
      if (created) fs::remove_all(out, ec);
      return exit_bad_input;
    }
  }
  if (!opt.resume) write_file_atomic((out / "scene.resolved.yaml").string(), resolved_yaml(p));

  const double dt = p.run.dt;
  const std::int64_t nsteps = std::llround(p.run.duration / dt);
  const std::int64_t obs_every = std::max<std::int64_t>(1, std::llround(p.output.observables_interval / dt));
  const std::int64_t snap_every =
      p.output.snapshot_interval > 0 ? std::max<std::int64_t>(1, std::llround(p.output.snapshot_interval / dt)) : 0;
  const std::int64_t ckpt_every =
      p.output.checkpoint_interval > 0 ? std::max<std::int64_t>(1, std::llround(p.output.checkpoint_interval / dt)) : 0;

  // observables.csv grows as the run goes, under a temporary name until the end.  A
  // resumed run cuts it back to the rows the checkpoint had seen.
  if (opt.resume) {
    if (!fs::exists(csv_part)) fs::rename(csv_final, csv_part);  // an interrupted run had finalised it
    fs::resize_file(csv_part, static_cast<std::uintmax_t>(cursor.csv_bytes));
  }
  std::ofstream csv(csv_part, opt.resume ? std::ios::app : std::ios::trunc);
  if (!opt.resume) csv << csv_header() << "\n";
  std::vector<Observables> rows;
  for (std::size_t k = 0; k < cursor.row_t.size(); ++k) {
    Observables o;
    o.t = cursor.row_t[k];
    o.e_k = cursor.row_ek[k];
    o.e_m = cursor.row_em[k];
    rows.push_back(o);
  }
  auto observe = [&] {
    rows.push_back(measure(w));
    csv << csv_row(rows.back()) << "\n";
  };
  int snap_index = cursor.snapshots;
  auto snapshot = [&](const std::string& name) {
    write_xyz((out / "snapshots" / name).string(), take_snapshot(w, p.output.snapshot_forces));
  };
  auto snap_name = [](int k) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "snap_%06d.xyz", k);
    return std::string(buf);
  };
  auto film = [&] {
    if (!hooks.frame || !hooks.next_frame_time) return;
    if (hooks.next_frame_time() <= w.time() + 0.5 * dt) hooks.frame(take_snapshot(w, false));
  };
  // A checkpoint holds the state after step k and every output written up to it.
  auto checkpoint = [&] {
    csv.flush();
    RunCursor c;
    c.csv_bytes = static_cast<std::int64_t>(fs::file_size(csv_part));
    c.snapshots = snap_index;
    for (const auto& r : rows) {
      c.row_t.push_back(r.t);
      c.row_ek.push_back(r.e_k);
      c.row_em.push_back(r.e_m);
    }
    // Movies: the segment filmed since the last checkpoint is closed first, so the checkpoint
    // never points at frames that are not safely on disk.
    if (hooks.checkpoint) c.film = hooks.checkpoint();
    if (analysis.enabled()) c.analysis = analysis.save_state();
    write_file_atomic(ckpt_path, encode_checkpoint(w.state(), c));
  };

  log << "magbeads: " << (opt.resume ? "resuming " : "running ")
      << (opt.scene_path.empty() ? "scene" : opt.scene_path) << ": N = " << w.size() << ", "
      << nsteps << " steps of " << dt << " s on " << w.threads() << " thread(s)";
  if (opt.resume) log << ", from step " << w.steps();
  log << "\n";
  const Margins margins = stability_margins(p);
  log << "magbeads: stability: " << summarize_margins(margins) << "\n";
  if (!margins.stable())
    log << "magbeads: warning: running with margins that are not met (--allow-unstable); `magbeads check` lists them\n";
  if (!opt.resume) {
    observe();
    if (snap_every) snapshot(snap_name(snap_index++));
    film();
    if (analysis.enabled()) analysis.sample(w, 0);
  }

  const std::int64_t first_step = w.steps();
  auto last_ckpt = std::chrono::steady_clock::now();
  Progress progress(log, p.run.duration);
  g_stop = false;
  StepStatus status;
  int code = exit_ok;
  // The steps run in stretches up to the next step at which anything is due (an observables
  // row, an analysis sample, a snapshot, a movie frame, a step checkpoint; at most 100 steps, so
  // that a stop signal, the wall-clock checkpoint and the progress line are seen within a
  // millisecond of simulated time): World::advance() runs a stretch in one parallel region.
  // Every output is written at the step it was before, when each step was taken alone.
  auto next_event = [&](std::int64_t k) {
    std::int64_t next = std::min<std::int64_t>(nsteps, k + 100);
    auto upto = [&](std::int64_t every) {
      if (every > 0) next = std::min(next, (k / every + 1) * every);
    };
    upto(obs_every);
    upto(snap_every);
    upto(ckpt_every);
    if (analysis.enabled()) next = std::min(next, analysis.next_due(k));
    if (hooks.frame && hooks.next_frame_time) {
      // film() takes a frame after the first step k with next_frame_time() <= k dt + dt / 2;
      // the floor below is never after it (one step early at worst: film() then waits).
      const double v = std::floor((hooks.next_frame_time() - 0.5 * dt) / dt);
      if (v < static_cast<double>(next)) next = std::max(k + 1, static_cast<std::int64_t>(v));
    }
    return std::max(next, k + 1);
  };
  for (std::int64_t k = w.steps(); k < nsteps;) {
    status = w.advance(next_event(k) - k);
    k = w.steps();
    if (!status.ok()) {
      code = exit_numerical;
      break;
    }
    if (k % obs_every == 0) observe();
    if (analysis.enabled()) analysis.sample(w, k);
    if (snap_every && k % snap_every == 0) snapshot(snap_name(snap_index++));
    film();
    // Checkpoints never change the state, so taking them on the wall clock keeps runs
    // deterministic.
    const bool wall_due = p.output.checkpoint_wall_interval > 0 &&
                          std::chrono::steady_clock::now() - last_ckpt >=
                              std::chrono::duration<double>(p.output.checkpoint_wall_interval);
    if (k < nsteps && ((ckpt_every && k % ckpt_every == 0) || wall_due)) {
      checkpoint();
      last_ckpt = std::chrono::steady_clock::now();
    }
    progress.update(w.time(), k - first_step);
    if (g_stop) {
      code = exit_interrupted;
      if (ckpt_every || p.output.checkpoint_wall_interval > 0) checkpoint();  // `--resume` continues from here
      break;
    }
  }
  progress.update(w.time(), w.steps() - first_step, true);
  const double wall = progress.elapsed();
  // Movie segments stay next to a checkpoint that stays (failed or interrupted runs), for --resume.
  const bool ckpt_stays = code != exit_ok && fs::exists(ckpt_path);
  if (hooks.finish) hooks.finish(ckpt_stays);

  // Final outputs, also after a failure or an interruption: nothing is lost.
  if (code == exit_ok && (rows.empty() || rows.back().t < w.time())) observe();
  csv.close();
  fs::rename(csv_part, csv_final, ec);
  snapshot(code == exit_numerical ? "failed.xyz" : "final.xyz");

  const Derived& d = w.derived();
  const TimeAverage avg = average_tail(rows, 2.0);
  nlohmann::json j;
  j["scene"] = opt.scene_path;
  j["status"] = code == exit_ok ? "ok" : code == exit_numerical ? "numerical failure" : "interrupted";
  if (!status.ok()) j["error"] = status.message;
  j["parameters"] = {{"N", w.size()},     {"lx_m", p.cell.lx},
                     {"ly_m", p.cell.ly},          {"h_m", p.cell.h},
                     {"sandpaper_thickness_m", p.cell.sandpaper_thickness},
                     {"periodic", p.cell.periodic}, {"frequency_Hz", p.cell.frequency},
                     {"gamma", p.cell.gamma},      {"k_n_N_per_m", p.contact.k_n},
                     {"k_t_N_s_per_m", p.contact.k_t}, {"mu", p.contact.mu},
                     {"e_bead", p.contact.e_bead}, {"e_floor", p.contact.e_floor},
                     {"e_lid", p.contact.e_lid},   {"e_side", p.contact.e_side},
                     {"floor_tilt_max_rad", p.contact.floor_tilt_max},
                     {"floor_damping", std::array{"normal", "vertical", "relative"}[static_cast<int>(p.contact.floor_damping)]},
                     {"wall_mass", std::array{"bead", "pair"}[static_cast<int>(p.contact.wall_mass)]},
                     {"floor_tilt", std::array{"cap", "angle"}[static_cast<int>(p.contact.floor_tilt)]},
                     {"gamma_n_kg_per_s", p.contact.gamma_n},
                     {"lid_friction", p.contact.lid_friction},
                     {"chi", p.magnetic.chi},      {"cutoff_m", p.magnetic.cutoff},
                     {"B_max_T", d.b_max},         {"dt_s", dt},
                     {"duration_s", p.run.duration}, {"seed", p.run.seed},
                     {"skin_m", p.neighbour.skin}, {"far_skin_m", p.neighbour.far_skin},
                     {"neighbour_sort", p.neighbour.sort}};
  j["derived"] = {{"mass_kg", d.mass},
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
  j["stability"] = nlohmann::json::object();
  for (const auto& m : margins.items)
    j["stability"][m.name] = {{"tau", m.tau}, {"steps", m.steps}, {"need", m.need}, {"ok", m.ok()}};
  j["stability"]["max_stable_dt_s"] = margins.max_stable_dt;
  j["stability"]["kinetic_energy_bound_J"] = kinetic_energy_bound(p);
  j["performance"] = {{"wall_time_s", wall},
                      {"steps", w.steps()},
                      {"steps_this_session", w.steps() - first_step},
                      {"resumed_from_step", first_step},
                      {"steps_per_s", wall > 0 ? (w.steps() - first_step) / wall : 0.0},
                      {"threads", w.threads()},
                      {"neighbour_rebuilds", w.rebuilds()},
                      {"dipole_list_rebuilds", w.far_rebuilds()},
                      {"dipole_kernel_calls", w.dipole_calls()}};
  j["final"] = rows.empty() ? nlohmann::json() : observables_json(rows.back());
  j["last_2s"] = {{"E_k_J", avg.e_k}, {"E_m_J", avg.e_m}, {"epsilon", avg.epsilon()},
                  {"samples", avg.samples}};
  if (analysis.enabled()) {
    analysis.write(opt.outdir);
    j["analysis"] = nlohmann::json::parse(analysis.summary_json());
  }
  write_file_atomic((out / "summary.json").string(), j.dump(2) + "\n");
  // A finished run needs no checkpoint; a failed or interrupted one keeps its last good one.
  if (code == exit_ok) fs::remove(ckpt_path, ec);

  if (code == exit_numerical) {
    log << "magbeads: numerical failure: " << status.message << "\n"
        << "magbeads: outputs up to t = " << w.time() << " s are in " << opt.outdir
        << " (snapshots/failed.xyz holds the failing state)\n";
  } else if (code == exit_interrupted) {
    log << "magbeads: interrupted at t = " << w.time() << " s; outputs so far are in " << opt.outdir << "\n";
  } else {
    std::string films;
    for (const auto& v : p.output.views) {
      if (v.mp4) films += ", " + v.name + ".mp4";
      if (v.png) films += ", " + v.name + "/";
    }
    log << "magbeads: done in " << std::fixed << std::setprecision(1) << wall << " s; outputs in "
        << opt.outdir << " (observables.csv, snapshots/, summary.json, scene.resolved.yaml" << films
        << ")\n";
  }
  return code;
}

}  // namespace magbeads::sim
