// Figure panels: several snapshots / views laid out in one labelled PNG, from a YAML spec.
//
//   output: fig5.png          # relative paths are relative to the spec file's directory
//   columns: 3                # default: number of panels
//   padding: 8                # [px] between and around panels (default 8)
//   font_size: 18             # [px] label size (default 18)
//   background: "#ffffff"     # page colour
//   gl: osmesa                # or egl
//   panels:
//     - snapshot: runs/h1.2/snapshots/final.xyz
//       view: {view: top, crop: [15 mm, 15 mm, 45 mm, 45 mm], width: 400, height: 400}
//       label: "h/a = 1.2"
//
// The spec is read by the scene loader (sim::load_panel_spec, sim/io/scene.hpp): view takes
// the keys of a scene's views (sim::ViewSpec), with the same units (sim/io/units.hpp), range
// checks and messages, and every problem is reported at once.
#pragma once

#include "render/gl_context.hpp"

#include <functional>
#include <ostream>
#include <string>

namespace magbeads::sim {
struct Params;
struct Snapshot;
struct ViewSpec;
enum class GlBackend;
}  // namespace magbeads::sim

namespace magbeads::render {

/// Reads a snapshot file (sim::read_xyz in the program; a stub in tests).
using SnapshotLoader = std::function<sim::Snapshot(const std::string& path)>;

/// Renders the panel figure described by the YAML file spec_yaml_path.  Returns 0 on success;
/// on a bad spec (unreadable or malformed file, unknown key, bad value, a snapshot that cannot
/// be read) writes every problem as "file:line:col: key: message", one a line, to err and
/// returns 2, the exit code of bad input, having written nothing; on any other failure (GL,
/// writing the PNG) writes the message and returns 1.
int run_panel(const std::string& spec_yaml_path, std::ostream& err);
/// Same, with a custom snapshot loader.
int run_panel(const std::string& spec_yaml_path, std::ostream& err, const SnapshotLoader& load);

/// `magbeads render SNAPSHOT.xyz -o out.png`: renders one snapshot with one view to a PNG.
/// Returns 0, or 1 with a message on err (unreadable snapshot, bad view, GL failure).
int render_snapshot_command(const std::string& xyz, const std::string& out_png, const sim::ViewSpec& view,
                            sim::GlBackend backend, std::ostream& err);

/// `magbeads render RUN_DIR`: films a run's snapshots after the fact.  The snapshots of
/// run_dir/snapshots (snap_NNNNNN.xyz in order, then final.xyz) are captured in time order by a
/// Filmer for the films of p (only the one named `film` when it is not empty; interval > 0
/// replaces their interval [s]), whose charts plot run_dir's observables.csv and structure.csv:
/// the same layout and pixels a film of the run itself has at the snapshots' times.  Writes
/// outdir/<name>.mp4 (or <name>/ PNGs) and nothing else.  Returns 0; 2 with a message on err for
/// bad input (no film, an unknown film name, no snapshots, an output that already exists, an
/// unreadable snapshot or CSV); 1 for GL or encoder failures.
int film_snapshots_command(const sim::Params& p, const std::string& run_dir, const std::string& outdir,
                           const std::string& film, double interval, std::ostream& err);

}  // namespace magbeads::render
