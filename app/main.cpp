// The `magbeads` command: run, sweep, check, render, panel, analyze and vtk.
//
// Exit codes: 0 success, 1 internal error, 2 bad input (nothing written),
// 3 numerical failure (outputs up to the failure kept), 4 interrupted.
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <optional>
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
#include "sim/run/run.hpp"

namespace {

using namespace magbeads;

// One entry per command: its name and its lines of the usage text.
struct CommandUsage {
  const char* name;
  const char* text;
};

const CommandUsage kCommands[] = {
    {"run",
     "  run SCENE.yaml [-o OUTDIR] [--set key=value]... [--threads N] [--gl osmesa|egl] [--force]\n"
     "      [--allow-unstable]\n"
     "      run a scene; OUTDIR defaults to runs/<scene>-<date>-<time>, a folder that holds\n"
     "      files is never written into without --force\n"
     "  run SCENE.yaml -o OUTDIR --resume [--threads N]\n"
     "      continue a killed or interrupted run from OUTDIR/checkpoint.bin, bit for bit\n"},
    {"sweep",
     "  sweep SCENE.yaml -o DIR [--set key=value]... [--threads N] [--force] [--resume]\n"
     "      run every variant of a scene's sweep: section into DIR/<key=value_...>/ and write\n"
     "      DIR/sweep.csv and DIR/sweep.json; `mpirun -np K magbeads sweep ...` spreads them\n"},
    {"check",
     "  check SCENE.yaml [--set key=value]... [--allow-unstable]\n"
     "      validate a scene and print derived quantities and stability margins; a dt or k_n\n"
     "      that the margins refuse is accepted (and reported) only with --allow-unstable\n"},
    {"render",
     "  render SNAPSHOT.xyz [--scene S] [--view top|side] [--color height|fixed|domain|chain|speed]\n"
     "         [--width W] [--height H] [--crop \"[X0, Y0, X1, Y1]\"] [--gl osmesa|egl] [-o out.png]\n"
     "         [--slab \"[LO, HI]\"]\n"
     "      render a saved snapshot without simulating; --crop is a window in cell coordinates\n"
     "      with units, as a view's crop key, e.g. --crop \"[15 mm, 15 mm, 45 mm, 45 mm]\";\n"
     "      --slab keeps a side view's beads between LO and HI along its viewing axis\n"},
    {"panel",
     "  panel SPEC.yaml\n"
     "      lay out several snapshots or views into one labelled PNG\n"},
    {"analyze",
     "  analyze SNAPSHOT.xyz [-o annotated.xyz] [--contact-tol T] [--scene S]\n"
     "      first-neighbour distances (Fig. 6), chains (Fig. 7), triangles, wedges and\n"
     "      herringbone domains (Figs. 9-10), lid fraction, stars, chain sizes and the first\n"
     "      two peaks of g(rho) (Sec. III-IV) of a snapshot, as JSON on stdout; -o writes the\n"
     "      snapshot with per-bead chain and domain fields for `render --color domain|chain`;\n"
     "      first neighbours are pairs closer than a (1 + T), T = 0.02 unless --contact-tol;\n"
     "      the lid threshold takes the sandpaper thickness of scene S (default 85 um)\n"},
    {"vtk", app::kVtkUsage},
};

const char* kExitCodes = "exit codes: 0 ok, 1 internal error, 2 bad input, 3 numerical failure, 4 interrupted\n";

// The whole usage text: every command, then the exit codes.
const std::string kUsage = [] {
  std::string u = "usage: magbeads <command> [options]\n\ncommands:\n";
  for (const CommandUsage& c : kCommands) u += c.text;
  return u + "\n" + kExitCodes;
}();

// The usage of one command (`magbeads COMMAND --help`); empty for an unknown command.
std::string command_usage(const std::string& command) {
  for (const CommandUsage& c : kCommands)
    if (command == c.name)
      return std::string("usage: magbeads ") + c.name + " [options]\n\n" + c.text + "\n" + kExitCodes;
  return "";
}

struct Args {
  std::string command, input, outdir, scene;
  std::vector<std::string> sets;
  std::vector<std::pair<std::string, std::string>> options;  // other --key value pairs
  bool force = false;
  bool resume = false;
  bool allow_unstable = false;  // --allow-unstable: run/check a scene whose stability margins are short
};

// The words after the command, one at a time; an option's value is the word after it.
struct ArgWords {
  int argc;
  char** argv;
  int i = 2;

  bool done() const { return i >= argc; }
  std::string next() { return argv[i++]; }
  // The value of option `opt`; false with a message when the line ends before it.
  bool value(const std::string& opt, std::string& out, std::string& err) {
    if (i >= argc) {
      err = "option " + opt + " needs a value";
      return false;
    }
    out = argv[i++];
    return true;
  }
};

// A switch without a value (--force, --resume, --allow-unstable); false when s is none.
bool read_switch(const std::string& s, Args& a) {
  if (s == "--force") {
    a.force = true;
  } else if (s == "--resume") {
    a.resume = true;
  } else if (s == "--allow-unstable") {
    a.allow_unstable = true;
  } else {
    return false;
  }
  return true;
}

// An option, or else the input file; false with a message on a malformed one.
bool read_word(ArgWords& w, const std::string& s, Args& a, std::string& err) {
  if (read_switch(s, a)) return true;
  if (s == "-o" || s == "--output") return w.value(s, a.outdir, err);
  if (s == "--scene") return w.value(s, a.scene, err);
  std::string v;
  if (s.rfind("--set=", 0) == 0) {
    a.sets.push_back(s.substr(6));
  } else if (s == "--set") {
    if (!w.value(s, v, err)) return false;
    a.sets.push_back(v);
  } else if (s == "--threads") {
    if (!w.value(s, v, err)) return false;
    a.sets.push_back("run.threads=" + v);
  } else if (s == "--gl") {
    if (!w.value(s, v, err)) return false;
    a.sets.push_back("output.gl=" + v);
    a.options.emplace_back("gl", v);
  } else if (s.rfind("--", 0) == 0 && s.size() > 2) {
    if (!w.value(s, v, err)) return false;
    a.options.emplace_back(s.substr(2), v);
  } else if (a.input.empty()) {
    a.input = s;
  } else {
    err = "unexpected argument '" + s + "'";
    return false;
  }
  return true;
}

// Parses argv; returns false with a message on a malformed command line.
bool parse_args(int argc, char** argv, Args& a, std::string& err) {
  if (argc < 2) {
    err = "no command given";
    return false;
  }
  a.command = argv[1];
  ArgWords w{argc, argv};
  while (!w.done())
    if (!read_word(w, w.next(), a, err)) return false;
  return true;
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
    std::cerr << "magbeads run: no scene file given\n" << kUsage;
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

int cmd_check(const Args& a) {
  if (a.input.empty()) {
    std::cerr << "magbeads check: no scene file given\n";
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

// --contact-tol T: first neighbours are pairs with |r_ij| < a (1 + T) (default 0.02, as a
// scene's analysis.contact_tol); T = 0 counts only beads that overlap.  False, with the
// message printed, on another option or a T outside [0, 1).
bool analyze_contact_tol(const Args& a, double& tol) {
  tol = sim::default_contact_tol;
  for (const auto& [k, v] : a.options) {
    if (k != "contact-tol") {
      std::cerr << "magbeads analyze: unknown option --" << k << "\n";
      return false;
    }
    char* end = nullptr;
    tol = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || !(tol >= 0.0 && tol < 1.0)) {
      std::cerr << "magbeads analyze: --contact-tol wants a number in [0, 1), got '" << v << "'\n";
      return false;
    }
  }
  return true;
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
    std::cerr << "magbeads analyze: no snapshot given\n";
    return app::exit_bad_input;
  }
  double tol = 0.0;
  sim::Snapshot s;
  Sandpaper sp;
  if (!analyze_contact_tol(a, tol) || !analyze_read_snapshot(a.input, s) || !analyze_sandpaper(a.scene, sp))
    return app::exit_bad_input;
  const SnapshotMeasures m = measure_snapshot(s, tol, sp.xi);
  print_analysis(a.input, s, tol, sp, m);
  if (!a.outdir.empty() && !write_annotated(a.outdir, s)) return app::exit_bad_input;
  return app::exit_ok;
}

// `magbeads --help`, `magbeads --version` and `magbeads COMMAND --help`: the text asked for,
// if the command line asks for one.
std::optional<std::string> asked_text(int argc, char** argv) {
  if (argc < 2) return std::nullopt;
  const std::string first = argv[1];
  if (first == "--help" || first == "-h" || first == "help") return kUsage;
  if (first == "--version") return std::string("magbeads ") + MAGBEADS_VERSION + "\n";
  // `magbeads COMMAND --help` prints that command's usage, whatever else the line holds.
  const std::string usage = command_usage(first);
  for (int i = 2; i < argc && !usage.empty(); ++i)
    if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") return usage;
  return std::nullopt;
}

int cmd_sweep(const Args& a) {
  return app::cmd_sweep({a.input, a.outdir, a.sets, a.force, a.resume,
                         [&a](const std::string& s, const std::vector<std::string>& sets) {
                           return sim::load_sweep(s, sets, {.allow_unstable = a.allow_unstable});
                         }},
                        std::cerr);
}

// Runs the command a names; an exception that escapes it is an internal error.
int dispatch(const Args& a) {
  try {
    if (a.command == "run") return cmd_run(a);
    if (a.command == "check") return cmd_check(a);
    if (a.command == "render") return app::cmd_render(a.input, a.outdir, a.scene, a.options, std::cerr);
    if (a.command == "panel") return app::cmd_panel(a.input, std::cerr);
    if (a.command == "analyze") return cmd_analyze(a);
    if (a.command == "sweep") return cmd_sweep(a);
    if (a.command == "vtk") return app::cmd_vtk({a.input, a.outdir, a.scene, a.force, a.options}, std::cout, std::cerr);
    std::cerr << "magbeads: unknown command '" << a.command << "'\n" << kUsage;
    return app::exit_bad_input;
  } catch (const std::exception& e) {
    std::cerr << "magbeads: internal error: " << e.what() << "\n";
    return app::exit_internal;
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (const std::optional<std::string> text = asked_text(argc, argv)) {
    std::cout << *text;
    return 0;
  }
  Args a;
  std::string err;
  if (!parse_args(argc, argv, a, err)) {
    std::cerr << "magbeads: " << err << "\n" << kUsage;
    return app::exit_bad_input;
  }
  return dispatch(a);
}
