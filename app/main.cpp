// The `magbeads` command: run, sweep, check, render, panel, analyze and vtk, on CLI11.
//
// Each command is one entry of kCommands: its name, its synopsis, summary and notes for the
// help, the function that declares its options (on its CLI11 subcommand) and the function that
// runs it.  A new command is one entry and those two functions.  The whole command line is read
// before a command touches anything: an unknown option (with the closest known one), an option
// without its value or with a malformed one exits 2, naming it, and nothing is written.
// Exit codes: sim/model/outcome.hpp.
#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "app/check.hpp"
#include "app/commands.hpp"
#include "app/commands_vtk.hpp"
#include "app/exit_code.hpp"
#include "app/progress.hpp"
#include "app/sweep.hpp"
#include "sim/analysis/analysis.hpp"
#include "sim/io/scene.hpp"
#include "sim/io/snapshot.hpp"
#include "sim/model/diagnostic.hpp"
#include "sim/run/run.hpp"

namespace {

using namespace magbeads;

/// What the command line gives a command.
struct Args {
  std::string input;              ///< the scene, snapshot or panel spec
  std::string outdir;             ///< -o: the output folder or file
  std::string scene;              ///< --scene
  std::vector<std::string> sets;  ///< --set, and the options that set a scene key (--threads, --gl, render's)
  bool force = false;             ///< --force
  bool resume = false;            ///< --resume
  bool allow_unstable = false;    ///< --allow-unstable: run/check a scene whose stability margins are short
  double contact_tol = sim::default_contact_tol;  ///< analyze --contact-tol
  std::string film;                               ///< render RUN_DIR --film: only this film
  std::string interval;                           ///< render RUN_DIR --interval: the frames' spacing, with its unit
};

// ---------------------------------------------------------------------------------------
// Options shared by several commands

// A check of an option's value: an integer >= lo ("--threads: expected an integer >= 0, got 'x'").
CLI::Validator integer_at_least(int lo) {
  return CLI::Validator(
      [lo](std::string& s) -> std::string {
        int v = 0;
        const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        if (ec == std::errc() && end == s.data() + s.size() && v >= lo) return "";
        return "expected an integer >= " + std::to_string(lo) + ", got '" + s + "'";
      },
      "");
}

// A check of an option's value: one of names, with the closest when it is none.
CLI::Validator one_of(const std::vector<std::string>& names) {
  return CLI::Validator(
      [names](std::string& s) -> std::string {
        for (const std::string& n : names)
          if (s == n) return "";
        std::string msg = "expected one of ";
        for (const std::string& n : names) msg += (&n == &names.front() ? "" : ", ") + n;
        msg += ", got '" + s + "'";
        if (auto best = sim::did_you_mean(s, names)) msg += "; did you mean " + *best + "?";
        return msg;
      },
      "");
}

// An option that sets a scene key: its value becomes "--set KEY=VALUE".
CLI::Option* scene_key_option(CLI::App& c, Args& a, const std::string& name, const std::string& key,
                              const std::string& what) {
  return c.add_option_function<std::string>(
      name, [&a, key](const std::string& v) { a.sets.push_back(key + "=" + v); }, what);
}

void add_input(CLI::App& c, Args& a, const std::string& name, const std::string& what) {
  c.add_option(name, a.input, what)->type_name("");
}
void add_sets(CLI::App& c, Args& a) {
  c.add_option("--set", a.sets, "override a scene key, e.g. --set cell.h=1.6mm; repeatable")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
}
void add_threads(CLI::App& c, Args& a) {
  scene_key_option(c, a, "--threads", "run.threads", "threads (run.threads; 0: all cores, one below 500 beads)")
      ->type_name("N")
      ->check(integer_at_least(0));
}
void add_gl(CLI::App& c, Args& a) {
  scene_key_option(c, a, "--gl", "output.gl", "OpenGL back end of the filmed views (output.gl)")
      ->type_name("osmesa|egl")
      ->check(one_of({"osmesa", "egl"}));
}
void add_allow_unstable(CLI::App& c, Args& a) {
  c.add_flag("--allow-unstable", a.allow_unstable, "accept a dt or k_n whose stability margins are short");
}

// ---------------------------------------------------------------------------------------
// run

void run_options(CLI::App& c, Args& a) {
  add_input(c, a, "SCENE.yaml", "the scene");
  c.add_option("-o,--output", a.outdir, "the run's folder (default runs/<scene>-<date>-<time>)")->type_name("OUTDIR");
  add_sets(c, a);
  add_threads(c, a);
  add_gl(c, a);
  c.add_flag("--force", a.force, "write into a folder that already holds files");
  c.add_flag("--resume", a.resume, "continue the run in OUTDIR from its checkpoint");
  add_allow_unstable(c, a);
}

std::string default_outdir(const std::string& scene) {
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
  return (std::filesystem::path("runs") / (std::filesystem::path(scene).stem().string() + "-" + stamp)).string();
}

void on_signal(int) { sim::request_stop(); }

int cmd_run(const Args& a) {
  if (a.input.empty()) {
    std::cerr << "magbeads run: no scene file given (magbeads run SCENE.yaml)\n";
    return app::exit_bad_input;
  }
  sim::Params p;
  try {
    p = sim::load_scene(a.input, a.sets, {.allow_unstable = a.allow_unstable});
  } catch (const sim::SceneError& e) {
    std::cerr << e.what() << "\nmagbeads: " << e.diagnostics.size()
              << " problem(s) in the scene; nothing was written\n";
    return app::exit_bad_input;
  }
  sim::RunOptions opt;
  if (a.resume && a.outdir.empty()) {
    std::cerr << "magbeads run --resume: name the run's folder with -o\n";
    return app::exit_bad_input;
  }
  opt.outdir = a.outdir.empty() ? default_outdir(a.input) : a.outdir;
  opt.resume = a.resume;
  opt.force = a.force;
  opt.scene_path = a.input;
  opt.make_hooks = [&p](const std::string& outdir) { return app::make_film_hooks(p, outdir); };
  opt.progress = app::progress_bar(std::cerr);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  return app::exit_code(sim::run_scene(p, opt, std::cerr));
}

// ---------------------------------------------------------------------------------------
// sweep

void sweep_options(CLI::App& c, Args& a) {
  add_input(c, a, "SCENE.yaml", "the sweep scene");
  c.add_option("-o,--output", a.outdir, "the sweep's folder (required)")->type_name("DIR");
  add_sets(c, a);
  add_threads(c, a);
  add_gl(c, a);
  c.add_flag("--force", a.force, "write into a folder that already holds files");
  c.add_flag("--resume", a.resume, "run the variants DIR does not hold finished, continue the others");
  add_allow_unstable(c, a);
}

int cmd_sweep(const Args& a) {
  return app::cmd_sweep({a.input, a.outdir, a.sets, a.force, a.resume,
                         [&a](const std::string& s, const std::vector<std::string>& sets) {
                           return sim::load_sweep(s, sets, {.allow_unstable = a.allow_unstable});
                         }},
                        std::cerr);
}

// ---------------------------------------------------------------------------------------
// check

void check_options(CLI::App& c, Args& a) {
  add_input(c, a, "SCENE.yaml", "the scene (or sweep scene)");
  add_sets(c, a);
  add_allow_unstable(c, a);
}

int cmd_check(const Args& a) {
  if (a.input.empty()) {
    std::cerr << "magbeads check: no scene file given (magbeads check SCENE.yaml)\n";
    return app::exit_bad_input;
  }
  try {
    if (sim::is_sweep_scene(a.input)) {
      const sim::Sweep sw = sim::load_sweep(a.input, a.sets, {.allow_unstable = a.allow_unstable});
      std::cout << a.input << ": valid sweep of " << sw.variants.size() << " variant(s):\n";
      for (const auto& v : sw.variants) std::cout << "  " << v.name << "\n";
      return app::exit_ok;
    }
    const sim::Params p = sim::load_scene(a.input, a.sets, {.allow_unstable = a.allow_unstable});
    std::cout << a.input << ": valid scene\n";
    app::print_check(p, std::cout);
    return app::exit_ok;
  } catch (const sim::SceneError& e) {
    std::cerr << e.what() << "\nmagbeads: " << e.diagnostics.size() << " problem(s) in the scene\n";
    return app::exit_bad_input;
  }
}

// ---------------------------------------------------------------------------------------
// render and panel (app/commands_render.cpp)

// Each option sets one key of the view drawn, so it is read and checked as a scene key is.
void render_options(CLI::App& c, Args& a) {
  add_input(c, a, "SNAPSHOT.xyz", "the snapshot (extended XYZ), or a run's output folder to film its snapshots");
  c.add_option("-o,--output", a.outdir,
               "the PNG (default: the snapshot's name with .png); for a run folder, the films' folder "
               "(default: RUN_DIR/snapshot_films)")
      ->type_name("out.png");
  c.add_option("--scene", a.scene, "take the view from this scene's first view (for a run folder: its films)")
      ->type_name("S");
  c.add_option("--film", a.film, "a run folder: film only this one of the films")->type_name("NAME");
  c.add_option("--interval", a.interval, "a run folder: time between frames, e.g. 0.1 s")->type_name("T");
  scene_key_option(c, a, "--view", "output.views[0].view", "top, side or perspective")->type_name("V");
  scene_key_option(c, a, "--color", "output.views[0].color_by", "height, fixed, domain, chain, speed or field")
      ->type_name("C");
  scene_key_option(c, a, "--width", "output.views[0].width", "image width [px]")
      ->type_name("W")
      ->check(integer_at_least(1));
  scene_key_option(c, a, "--height", "output.views[0].height", "image height [px]")
      ->type_name("H")
      ->check(integer_at_least(1));
  scene_key_option(c, a, "--crop", "output.views[0].crop", "window of the cell, e.g. \"[15 mm, 15 mm, 45 mm, 45 mm]\"")
      ->type_name("\"[X0, Y0, X1, Y1]\"");
  scene_key_option(c, a, "--slab", "output.views[0].slab", "a side view's band along its viewing axis")
      ->type_name("\"[LO, HI]\"");
  add_gl(c, a);
}

int cmd_render(const Args& a) {
  return app::cmd_render(a.input, a.outdir, a.scene, a.sets, a.film, a.interval, std::cerr);
}

void panel_options(CLI::App& c, Args& a) { add_input(c, a, "SPEC.yaml", "the panel spec"); }

int cmd_panel(const Args& a) { return app::cmd_panel(a.input, std::cerr); }

// ---------------------------------------------------------------------------------------
// analyze

void analyze_options(CLI::App& c, Args& a) {
  add_input(c, a, "SNAPSHOT.xyz", "the snapshot (extended XYZ)");
  c.add_option("-o,--output", a.outdir, "write the snapshot with per-bead chain and domain fields")
      ->type_name("annotated.xyz");
  c.add_option("--contact-tol", a.contact_tol, "first neighbours are closer than a (1 + T); default 0.02")
      ->type_name("T")
      ->check(CLI::Validator(
          [](std::string& s) -> std::string {
            char* end = nullptr;
            const double t = std::strtod(s.c_str(), &end);
            if (!s.empty() && *end == '\0' && t >= 0.0 && t < 1.0) return "";
            return "expected a number in [0, 1), got '" + s + "'";
          },
          ""));
  c.add_option("--scene", a.scene, "take the sandpaper thickness (the lid threshold) from this scene")->type_name("S");
}

// The snapshot to analyse; false, with the message printed, when it cannot be read.
bool analyze_read_snapshot(const std::string& path, sim::Snapshot& s) {
  try {
    s = sim::read_xyz(path);
  } catch (const sim::XyzError& e) {
    std::cerr << "magbeads analyze: " << e.what() << "\n";
    return false;
  }
  return true;
}

// The sandpaper thickness xi places the lid threshold (sim::lid_threshold); a snapshot does
// not carry it, so it comes from --scene or is the calibrated 85 um (Sec. II B).
struct Sandpaper {
  double xi = sim::default_sandpaper_thickness;
  std::string from = "default";
};

// The sandpaper of --scene (the default without it); false, with the message printed, when
// that scene is not valid.
bool analyze_sandpaper(const std::string& scene, Sandpaper& sp) {
  if (scene.empty()) return true;
  try {
    sp.xi = sim::load_scene(scene, {}, {.allow_unstable = true}).cell.sandpaper_thickness;
    sp.from = scene;
  } catch (const sim::SceneError& e) {
    std::cerr << e.what() << "\nmagbeads analyze: --scene " << scene << " is not a valid scene\n";
    return false;
  }
  return true;
}

// What analyze measures in a snapshot.
struct SnapshotMeasures {
  sim::Structure st;
  int in_domain = 0;
  sim::BuckledMeasures bm;
  sim::GPeaks pk;
};

// Annotates s (its chain and domain fields) and measures it.
SnapshotMeasures measure_snapshot(sim::Snapshot& s, double tol, double xi) {
  SnapshotMeasures m;
  m.st = sim::annotate(s, tol);
  for (const int d : m.st.domain) m.in_domain += d >= 0;
  m.bm = sim::buckled_measures(s, m.st.neighbours, m.st.chain, m.st.triangles, xi);
  m.pk = sim::g_peaks(sim::pair_correlation(s), m.st.distances.pairs > 0 ? m.st.distances.drho : 0.0);
  return m;
}

// JSON has no NaN: a number not found is null.
std::string json_number(double v) {
  std::ostringstream o;
  o.precision(10);
  if (std::isfinite(v))
    o << v;
  else
    o << "null";
  return o.str();
}

// d_z, d_rho and their spreads are averages over first-neighbour pairs: without a pair there
// is no value, and JSON says so with null (as the sweep tables do), not with a 0 that reads
// as a measurement.
std::string json_per_pair(const sim::Structure& st, double v) {
  if (st.distances.pairs == 0) return std::string("null");
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}

// The text of a JSON string, quotes and backslashes escaped.
std::string json_escaped(const std::string& s) {
  std::string out;
  for (const char c : s) out += c == '"' || c == '\\' ? std::string("\\") + c : std::string(1, c);
  return out;
}

// The snapshot, the contact tolerance and the first-neighbour distances.
void print_distances(std::ostream& o, const std::string& path, const sim::Snapshot& s, double tol,
                     const sim::Structure& st) {
  const double a_m = s.diameter;
  o << "  \"snapshot\": \"" << path << "\",\n"
    << "  \"beads\": " << s.size() << ",\n"
    << "  \"contact_tol\": " << tol << ",\n"
    << "  \"time_s\": " << s.time << ",\n"
    << "  \"contact_pairs\": " << st.neighbours.pairs.size() << ",\n"
    << "  \"d_z_over_a\": " << json_per_pair(st, st.distances.dz / a_m) << ",\n"
    << "  \"d_z_std_over_a\": " << json_per_pair(st, st.distances.dz_std / a_m) << ",\n"
    << "  \"d_rho_over_a\": " << json_per_pair(st, st.distances.drho / a_m) << ",\n"
    << "  \"d_rho_std_over_a\": " << json_per_pair(st, st.distances.drho_std / a_m) << ",\n";
}

// Chains, triangles, domains, the lid and stars.
void print_structure(std::ostream& o, const sim::Snapshot& s, const Sandpaper& sp, const SnapshotMeasures& m) {
  const sim::BuckledMeasures& bm = m.bm;
  std::string sizes;
  for (const int c : bm.chain_sizes) sizes += (sizes.empty() ? "" : ", ") + std::to_string(c);
  o << "  \"chains\": " << m.st.chain.count() << ",\n"
    << "  \"N_c\": " << m.st.chain.mean << ",\n"
    << "  \"N_c_std\": " << m.st.chain.std_dev << ",\n"
    << "  \"upright_triangles\": " << m.st.triangles.size() << ",\n"
    << "  \"wedges\": " << m.st.wedge.size() << ",\n"
    << "  \"beads_in_domains\": " << m.in_domain << ",\n"
    << "  \"sandpaper_thickness_m\": " << sp.xi << ",\n"
    << "  \"sandpaper_thickness_from\": \"" << json_escaped(sp.from) << "\",\n"
    << "  \"lid_threshold_over_a\": " << json_number(sim::lid_threshold(s.h, sp.xi) / s.diameter) << ",\n"
    << "  \"lid_beads\": " << bm.lid_beads << ",\n"
    << "  \"lid_fraction\": " << json_number(bm.lid_fraction) << ",\n"
    << "  \"stars\": " << bm.stars << ",\n"
    << "  \"star_beads\": " << bm.star_beads << ",\n"
    << "  \"star_bead_fraction\": " << json_number(bm.star_bead_fraction) << ",\n"
    << "  \"upright_fraction\": " << json_number(bm.upright_fraction) << ",\n"
    << "  \"chain_size_counts\": [" << sizes << "],\n"
    << "  \"long_chain_beads\": " << bm.long_chain_beads << ",\n";
}

// The first two peaks of g(rho), the object's last fields.
void print_g_peaks(std::ostream& o, const sim::Snapshot& s, const sim::GPeaks& pk) {
  const double a_m = s.diameter;
  o << "  \"g_peak1_over_a\": " << json_number(pk.rho1 / a_m) << ",\n"
    << "  \"g_peak1_height\": " << json_number(pk.g1) << ",\n"
    << "  \"g_peak2_over_a\": " << json_number(pk.rho2 / a_m) << ",\n"
    << "  \"g_peak2_height\": " << json_number(pk.g2) << ",\n"
    << "  \"g_peak2_over_drho\": " << json_number(pk.rho2_over_drho()) << ",\n"
    << "  \"g_peak_ratio\": " << json_number(pk.ratio()) << "\n";
}

// The whole analysis as one JSON object on stdout.
void print_analysis(const std::string& path, const sim::Snapshot& s, double tol, const Sandpaper& sp,
                    const SnapshotMeasures& m) {
  std::cout.precision(10);
  std::cout << "{\n";
  print_distances(std::cout, path, s, tol, m.st);
  print_structure(std::cout, s, sp, m);
  print_g_peaks(std::cout, s, m.pk);
  std::cout << "}\n";
}

// -o: the snapshot with its chain and domain fields; false, with the message printed, when it
// cannot be written.
bool write_annotated(const std::string& path, const sim::Snapshot& s) {
  try {
    sim::write_xyz(path, s);
  } catch (const std::exception& e) {
    std::cerr << "magbeads analyze: cannot write " << path << ": " << e.what() << "\n";
    return false;
  }
  return true;
}

int cmd_analyze(const Args& a) {
  if (a.input.empty()) {
    std::cerr << "magbeads analyze: no snapshot given (magbeads analyze SNAPSHOT.xyz)\n";
    return app::exit_bad_input;
  }
  sim::Snapshot s;
  Sandpaper sp;
  if (!analyze_read_snapshot(a.input, s) || !analyze_sandpaper(a.scene, sp)) return app::exit_bad_input;
  const SnapshotMeasures m = measure_snapshot(s, a.contact_tol, sp.xi);
  print_analysis(a.input, s, a.contact_tol, sp, m);
  if (!a.outdir.empty() && !write_annotated(a.outdir, s)) return app::exit_bad_input;
  return app::exit_ok;
}

// ---------------------------------------------------------------------------------------
// vtk (the command's body: app/commands_vtk.cpp)

void vtk_options(CLI::App& c, Args& a) {
  add_input(c, a, "RUN_DIR", "the run's folder (its snapshots/ and scene.resolved.yaml)");
  c.add_option("-o,--output", a.outdir, "where the series goes (default RUN_DIR/vtk)")->type_name("OUT");
  c.add_option("--scene", a.scene, "the scene whose contact law applies (default RUN_DIR/scene.resolved.yaml)")
      ->type_name("S");
  c.add_flag("--force", a.force, "write into a folder that already holds files");
}

int cmd_vtk(const Args& a) { return app::cmd_vtk({a.input, a.outdir, a.scene, a.force}, std::cout, std::cerr); }

// ---------------------------------------------------------------------------------------
// The commands

/// One command: its help (synopsis after "magbeads NAME", one-line summary, notes), the
/// function that declares its options and the function that runs it.
struct Command {
  const char* name;
  const char* synopsis;
  const char* summary;
  const char* notes;
  void (*options)(CLI::App&, Args&);
  int (*run)(const Args&);
};

const Command kCommands[] = {
    {"run",
     "SCENE.yaml [-o OUTDIR] [--set key=value]... [--threads N] [--gl osmesa|egl] [--force]\n"
     "                    [--allow-unstable]\n"
     "       magbeads run SCENE.yaml -o OUTDIR --resume [--threads N]",
     "run a scene into a folder of outputs",
     "OUTDIR defaults to runs/<scene>-<date>-<time>; a folder that holds files is never written into\n"
     "without --force.  --resume continues a killed or interrupted run from OUTDIR/checkpoint.bin,\n"
     "bit for bit.",
     run_options, cmd_run},
    {"sweep", "SCENE.yaml -o DIR [--set key=value]... [--threads N] [--force] [--resume]",
     "run every variant of a sweep scene",
     "Each variant of the scene's sweep: section runs into DIR/<key=value_...>/, and the table of\n"
     "all of them is DIR/sweep.csv and DIR/sweep.json; `mpirun -np K magbeads sweep ...` spreads\n"
     "the variants over K processes.",
     sweep_options, cmd_sweep},
    {"check", "SCENE.yaml [--set key=value]... [--allow-unstable]",
     "validate a scene and print its derived quantities and stability margins",
     "A dt or k_n that the margins refuse is accepted (and reported) only with --allow-unstable.", check_options,
     cmd_check},
    {"render",
     "SNAPSHOT.xyz [--scene S] [--view top|side] [--color height|fixed|domain|chain|speed]\n"
     "                       [--width W] [--height H] [--crop \"[X0, Y0, X1, Y1]\"] [--slab \"[LO, HI]\"]\n"
     "                       [--gl osmesa|egl] [-o out.png]\n"
     "       magbeads render RUN_DIR [--scene S] [--film NAME] [--interval T] [-o OUTDIR]",
     "render a saved snapshot without simulating, or film a run's snapshots",
     "--crop is a window in cell coordinates with units, as a view's crop key, e.g.\n"
     "--crop \"[15 mm, 15 mm, 45 mm, 45 mm]\"; --slab keeps a side view's beads between LO and HI\n"
     "along its viewing axis.  Without --scene the view is a default top view.\n"
     "Given a run's output folder, render films its snapshots/snap_*.xyz and final.xyz through the\n"
     "run's films (or --scene S's) with the run's CSVs, into RUN_DIR/snapshot_films by default.",
     render_options, cmd_render},
    {"panel", "SPEC.yaml", "lay out several snapshots or views into one labelled PNG",
     "The spec names the PNG, its snapshots, each with its view and label, and the layout\n"
     "(columns, padding, font_size, background).",
     panel_options, cmd_panel},
    {"analyze", "SNAPSHOT.xyz [-o annotated.xyz] [--contact-tol T] [--scene S]",
     "measure the structure of a snapshot, as JSON on stdout",
     "First-neighbour distances (Fig. 6), chains (Fig. 7), triangles, wedges and herringbone domains\n"
     "(Figs. 9-10), lid fraction, stars, chain sizes and the first two peaks of g(rho) (Sec. III-IV).\n"
     "-o writes the snapshot with per-bead chain and domain fields for `render --color domain|chain`;\n"
     "the lid threshold takes the sandpaper thickness of scene S (default 85 um).",
     analyze_options, cmd_analyze},
    {"vtk", "RUN_DIR [-o OUT] [--scene S] [--force]",
     "write an existing run's snapshots as a VTK time series for ParaView",
     "What output.vtk writes during a run: OUT (default RUN_DIR/vtk) gets beads.pvd, contacts.pvd and\n"
     "cell.vtp; contacts are recomputed from positions with the analysis' contact rule and their\n"
     "normal forces with the contact law of RUN_DIR/scene.resolved.yaml (or S).",
     vtk_options, cmd_vtk},
};

const Command* find_command(const std::string& name) {
  for (const Command& c : kCommands)
    if (name == c.name) return &c;
  return nullptr;
}

// The help in magbeads' form: the synopsis first, then the summary, the options and the notes.
class Help : public CLI::Formatter {
 public:
  std::string make_usage(const CLI::App* app, std::string name) const override {
    const Command* c = find_command(app->get_name());
    return "usage: " + name + (c ? std::string(" ") + c->synopsis : std::string(" <command> [options]")) + "\n";
  }
  std::string make_help(const CLI::App* app, std::string name, CLI::AppFormatMode mode) const override {
    if (mode == CLI::AppFormatMode::Sub) return make_expanded(app);
    return make_usage(app, name) + "\n" + app->get_description() + "\n" + make_positionals(app) +
           make_groups(app, mode) + make_subcommands(app, mode) + "\n" + make_footer(app);
  }
};

// The command line of the program: every command, its options, its help.
std::unique_ptr<CLI::App> command_line(Args& a) {
  auto app = std::make_unique<CLI::App>("the magnetised-bead simulator", "magbeads");
  app->formatter(std::make_shared<Help>());
  app->set_version_flag("--version", std::string("magbeads ") + MAGBEADS_VERSION);
  app->require_subcommand(1);
  app->footer("Run `magbeads COMMAND --help` for a command's options.\n\n" + sim::exit_codes_text());
  for (const Command& c : kCommands) {
    CLI::App* sub = app->add_subcommand(c.name, c.summary);
    sub->allow_extras();  // the words no option takes are reported by unknown_words()
    sub->footer(std::string(c.notes) + "\n\n" + sim::exit_codes_text());
    c.options(*sub, a);
  }
  return app;
}

// The option names of a command ("--set", "-o", ...), for did-you-mean.
std::vector<std::string> option_names(const CLI::App& c) {
  std::vector<std::string> names;
  for (const CLI::Option* o : c.get_options()) {
    for (const std::string& l : o->get_lnames()) names.push_back("--" + l);
    for (const std::string& s : o->get_snames()) names.push_back("-" + s);
  }
  return names;
}

// The problem with the words no option of command c took: the first unknown option, with the
// closest known one, or else a word too many; empty when every word was taken.
std::string unknown_words(const CLI::App& c) {
  const std::vector<std::string> rest = c.remaining();
  for (const std::string& w : rest) {
    if (w.size() < 2 || w[0] != '-' || std::isdigit(static_cast<unsigned char>(w[1]))) continue;
    const std::string name = w.substr(0, w.find('='));
    std::string msg = "unknown option " + name;
    if (auto best = sim::did_you_mean(name, option_names(c))) msg += "; did you mean " + *best + "?";
    return msg;
  }
  return rest.empty() ? std::string() : "unexpected argument '" + rest.front() + "'";
}

// The message of a command line CLI11 refused, in the words of magbeads' other errors.
std::string parse_error_message(const CLI::ParseError& e) {
  const std::string what = e.what();
  if (dynamic_cast<const CLI::ExtrasError*>(&e)) return "unexpected argument(s): " + what.substr(what.find(": ") + 2);
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&e)) {
    // "--set: 1 required KEY=VALUE missing"
    const auto colon = what.find(':');
    if (colon != std::string::npos && what.find("missing") != std::string::npos)
      return "option " + what.substr(0, colon) + " needs a value";
  }
  return what;
}

}  // namespace

int main(int argc, char** argv) {
  // The command first: an unknown one is named (with the closest), before CLI11 reads the rest.
  if (argc < 2) {
    std::cerr << "magbeads: no command given; run `magbeads --help` for the commands\n";
    return app::exit_bad_input;
  }
  const std::string first = argv[1];
  std::vector<std::string> names;
  for (const Command& c : kCommands) names.emplace_back(c.name);
  if (first == "help") {
    argv[1] = const_cast<char*>("--help");
  } else if (first[0] == '-' && first != "-h" && first != "--help" && first != "--version") {
    std::cerr << "magbeads: unknown option " << first;
    if (auto best = sim::did_you_mean(first, {"--help", "--version"})) std::cerr << "; did you mean " << *best << "?";
    std::cerr << "\nrun `magbeads --help` for the commands\n";
    return app::exit_bad_input;
  } else if (first[0] != '-' && !find_command(first)) {
    std::cerr << "magbeads: unknown command '" << first << "'";
    if (auto best = sim::did_you_mean(first, names)) std::cerr << "; did you mean " << *best << "?";
    std::cerr << "\nrun `magbeads --help` for the commands\n";
    return app::exit_bad_input;
  }

  Args a;
  const std::unique_ptr<CLI::App> cli = command_line(a);
  try {
    cli->parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return cli->exit(e);  // --help, --version
    std::cerr << "magbeads " << (find_command(first) ? first : std::string()) << ": " << parse_error_message(e)
              << "\nrun `magbeads " << (find_command(first) ? first + " " : std::string())
              << "--help` for its options\n";
    return app::exit_bad_input;
  }
  const Command* c = find_command(first);
  if (const std::string bad = unknown_words(*cli->get_subcommand(c->name)); !bad.empty()) {
    std::cerr << "magbeads " << c->name << ": " << bad << "\nrun `magbeads " << c->name << " --help` for its options\n";
    return app::exit_bad_input;
  }
  try {
    return c->run(a);
  } catch (const std::exception& e) {
    std::cerr << "magbeads: internal error: " << e.what() << "\n";
    return app::exit_internal;
  }
}
