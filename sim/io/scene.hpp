// Scene files: YAML in, Params out, every problem reported at once with file:line:col.
//
// A scene states only what differs from the paper's defaults (params.hpp).  Keys are the
// dotted C++ field names (cell.h, contact.k_n, ...), written in their section
//   cell:
//     h: 1.8 mm
// or dotted at the top level ("cell.h: 1.8 mm"); quantities take units ("1.8 mm", "300 G",
// see units.hpp) or are plain SI numbers.  The field is one of
//   field.points: [[0 s, 0 G], [10 s, 300 G]]          (piecewise linear)
//   field.b: 300 G                                      (constant: points {{0, B}})
//   field.ramp: {rate: 30 G/s, to: 300 G, start: 0 s}   (points {{start, from}, {start + |to - from|/rate, to}};
//                                                        from defaults to 0)
// output.views is a list of maps with ViewSpec's field names.  One table in scene_keys.cpp
// drives parsing, range checks, did-you-mean suggestions, same_params() and
// resolved_yaml(); the defaults are Params' own initialisers.  Figure panel specs
// (load_panel_spec, `magbeads panel`) are read by the same machinery: their views by the
// same view table, so a view key is one table entry for scenes and panels alike.  yaml-cpp
// stays private to the loader's files (scene.cpp lists them).  Loading never writes a file.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "sim/model/diagnostic.hpp"
#include "sim/model/params.hpp"

namespace magbeads::sim {

/// Thrown by load_scene*, load_sweep and load_panel_spec*: every problem found; what() is every Diagnostic::str(), one
/// a line.
struct SceneError : std::runtime_error {
  explicit SceneError(std::vector<Diagnostic> diags);
  std::vector<Diagnostic> diagnostics;
};

/// How to load a scene.
struct LoadOptions {
  /// Accept a scene whose stability margins (sim/physics/stability.hpp: dt against the contact,
  /// vibration and magnetic times, the predicted overlap) are short; `--allow-unstable`.
  bool allow_unstable = false;
};

/// Loads a scene file, applies overrides ("dotted.key=value", value parsed as a YAML
/// scalar or flow collection, e.g. "cell.h=2 mm", "field.points=[[0 s, 0 G], [5 s, 1 mT]]",
/// "output.views[0].width=1280"), validates everything and throws SceneError listing every
/// problem.  Overrides may also name a whole section ("cell={h: 2 mm, lx: 30 mm}"); an
/// override of any form of the field replaces the file's field.  Relative init.file paths
/// are resolved against the scene file's directory (against the working directory for
/// --set) and stored absolute, so a resolved scene can be loaded from anywhere.
Params load_scene(const std::string& path, const std::vector<std::string>& overrides = {}, const LoadOptions& opt = {});
/// As load_scene, from text; name is used in diagnostics and its directory resolves init.file.
Params load_scene_text(const std::string& text, const std::string& name, const std::vector<std::string>& overrides = {},
                       const LoadOptions& opt = {});

/// Every key with its value (SI numbers in the shortest text that reads back exactly,
/// std::to_chars, as exact as "%.17g"), one section per struct; the field is
/// written as points.  load_scene_text(resolved_yaml(p), ...) == p exactly.
std::string resolved_yaml(const Params& p);

/// One key whose value differs between two resolved scenes.
struct ResolvedDifference {
  std::string key;  ///< dotted key, e.g. "run.seed" ("output.views" for any view field)
  std::string a;    ///< its value in the first text, as written there ("absent" when missing)
  std::string b;    ///< its value in the second text
};

/// The keys whose values differ between two resolved scenes (texts of resolved_yaml()), in
/// file order; keys named in `ignore` (e.g. run.threads, which changes no result) are left
/// out.  Empty when they agree.
std::vector<ResolvedDifference> resolved_differences(const std::string& a, const std::string& b,
                                                     const std::vector<std::string>& ignore = {});

/// Semantic checks on an assembled Params (also used by the CLI `check`): ranges of single
/// keys and the cross-key rules (gap h - xi > a, beads fit, dt resolves contacts and the
/// vibration and the overlap stays below a/100, field points increasing, init file exists, views encodable, ...).
/// Each problem is a Diagnostic with its key; file and line are left empty.
///
/// Bead capacity: N <= floor(0.9 Lx Ly / (a^2 sqrt(3)/2)) * layers, i.e. 90% of hexagonal
/// close packing per layer, with layers = 1 + floor((h - xi - a) / (a sqrt(2/3))) stacked
/// close-packed layers in the gap.  The stability margins come from stability_diagnostics()
/// (sim/physics/stability.hpp) and are left out with opt.allow_unstable.
std::vector<Diagnostic> validate(const Params& p, const LoadOptions& opt = {});

/// Exact equality of every field (used by the round-trip rule of resolved_yaml).
bool same_params(const Params& a, const Params& b);

/// Every scene key the loader knows, dotted, in table order (views' keys as
/// "output.views[].name" etc.), for documentation and completion.
std::vector<std::string> scene_keys();

/// One variant of a sweep: the values it gives the swept keys, and its whole scene.
struct SweepVariant {
  std::string name;                 ///< folder name, "cell.h=1.2mm_run.seed=1" (letters, digits, . + - = _)
  std::vector<std::string> values;  ///< per swept key, the value as written ("1.2 mm")
  std::vector<double> si;           ///< per swept key, the value in SI units when it is one number, else NaN
  Params params;                    ///< the scene with these values
};

/// A sweep scene expanded (`magbeads sweep`).
struct Sweep {
  std::vector<std::string> keys;       ///< swept keys, in the order the sweep: map gives them
  std::vector<SweepVariant> variants;  ///< the Cartesian product of the values, first key slowest
};

/// Loads a sweep scene: a scene with a top-level map `sweep: {dotted.key: [v1, v2, ...], ...}`.
/// Each variant is loaded as a plain scene whose swept keys take one combination of the
/// values (a swept key must not also be given elsewhere in the file or by --set); overrides
/// apply to every variant, and "sweep.KEY=[...]" replaces or adds one swept key
/// ("sweep={...}" all of them).  Every variant is validated; SceneError lists the problems
/// of all of them, each value's at its own line and column.  Plain load_scene() refuses a
/// scene with a sweep: section.
Sweep load_sweep(const std::string& path, const std::vector<std::string>& overrides = {}, const LoadOptions& opt = {});

/// True when the file is a YAML map with a top-level sweep: key (false on any problem).
bool is_sweep_scene(const std::string& path);

/// One panel of a figure (`magbeads panel`): a snapshot drawn with a view, under a label.
struct PanelItem {
  std::string snapshot;    ///< the snapshot file, absolute (relative paths resolve against the spec's directory)
  ViewSpec view;           ///< the view, with the keys and checks of a scene's output.views[i]
  std::string label;       ///< text above the panel; empty = none
  Diagnostic snapshot_at;  ///< file, line, column and key of the snapshot value (message empty), for later errors
  Diagnostic view_at;      ///< the same for the view (the panel itself when it has no view)
};

/// A figure panel spec: several snapshots, each with its view and label, laid out in one PNG.
///   output: fig5.png      # the PNG to write (required; relative to the spec's directory)
///   columns: 3            # panels per row (default: all in one row)
///   padding: 8            # [px] between and around panels, 0..1000
///   font_size: 18         # [px] of the labels, 4..400
///   background: "#ffffff" # page colour
///   gl: osmesa            # or egl
///   panels:               # a non-empty list of {snapshot, view, label}
///     - {snapshot: final.xyz, view: {view: top, width: 400, height: 400}, label: "h/a = 1.2"}
/// A view takes the keys of a scene's views (view_table() in scene_keys.cpp), read and range-checked
/// by the same table entries; the rules that only concern filming (even sizes for H.264, png or
/// mp4 set, distinct names, names usable as file stems, color_range increasing) do not apply.
struct PanelSpec {
  std::string output;  ///< the PNG, absolute
  int columns = 0;     ///< panels per row; the number of panels when the spec does not say
  int padding = 8;     ///< [px]
  int font_size = 18;  ///< [px]
  std::string background = "#ffffff";
  GlBackend gl = GlBackend::osmesa;
  std::vector<PanelItem> panels;
};

/// Loads a panel spec file; throws SceneError listing every problem (unknown keys with
/// did-you-mean suggestions, bad values, values out of range), each at its line and column.
PanelSpec load_panel_spec(const std::string& path);
/// As load_panel_spec, from text; name is used in diagnostics and its directory resolves paths.
PanelSpec load_panel_spec_text(const std::string& text, const std::string& name);
/// As load_panel_spec, without throwing: the spec as far as it reads (a value that is wrong
/// keeps its default; a panel whose snapshot is missing or wrong has an empty snapshot), and
/// every problem in problems, in line order.  For `magbeads panel`, which adds the problems
/// of the snapshots the spec names, so that all of them come out together.
PanelSpec read_panel_spec(const std::string& path, std::vector<Diagnostic>& problems);

/// Every panel spec key, dotted, in table order ("panels[].snapshot", "panels[].view.width", ...).
std::vector<std::string> panel_spec_keys();

}  // namespace magbeads::sim
