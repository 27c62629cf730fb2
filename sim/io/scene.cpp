// Scene loader.  The only file of sim/ that sees yaml-cpp.
//
// One table per struct (params_table() for Params, view_table() for ViewSpec, panel_table()
// and panel_item_table() for panel specs) lists every key once: its dotted name, its
// dimension, its allowed range and an accessor to the field.  Parsing, defaults (the fields'
// own initialisers), range checks, did-you-mean suggestions, same_params() and
// resolved_yaml() all walk these tables.
//
// Loading runs in three stages, and collects every problem before throwing:
//   1. collect: the YAML file (and then the --set overrides) become a flat list of
//      assignments "dotted.key = node", with unknown and duplicated keys reported;
//   2. apply: each assignment is converted into its field of a default Params, with
//      type/unit/NaN problems reported at the value's line and column;
//   3. validate(): range and cross-key rules on the assembled Params; each problem is
//      placed at the line of the key it names.
#include "sim/io/scene.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <tuple>
#include <variant>

#include "sim/io/snapshot.hpp"
#include "sim/io/units.hpp"
#include "sim/model/columns.hpp"
#include "sim/model/idealized.hpp"
#include "sim/physics/stability.hpp"

namespace magbeads::sim {

// ---------------------------------------------------------------------------------------
// Diagnostics

namespace {
std::string join_diagnostics(const std::vector<Diagnostic>& d) {
  std::string s;
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (i) s += '\n';
    s += d[i].str();
  }
  return s;
}
}  // namespace

SceneError::SceneError(std::vector<Diagnostic> diags)
    : std::runtime_error(join_diagnostics(diags)), diagnostics(std::move(diags)) {}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------
// Number formatting

// Short human form with sig significant digits: 0.915, 3.2e-4, 5e-5, 2291.
std::string num(double v, int sig = 3) {
  if (v == 0.0) return "0";
  if (!std::isfinite(v)) return std::isnan(v) ? "NaN" : (v > 0 ? "Inf" : "-Inf");
  char buf[64];
  if (v == std::trunc(v) && std::fabs(v) < 1e15) {  // integers in full: 16384, 2291
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  const int e = static_cast<int>(std::floor(std::log10(std::fabs(v))));
  if (e >= -3 && e < 6) {
    std::snprintf(buf, sizeof buf, "%.*g", sig, v);
    return buf;
  }
  std::snprintf(buf, sizeof buf, "%.*e", sig - 1, v);
  std::string s = buf;
  const auto epos = s.find('e');
  std::string mant = s.substr(0, epos), ex = s.substr(epos + 1);
  if (mant.find('.') != std::string::npos) {
    while (mant.back() == '0') mant.pop_back();
    if (mant.back() == '.') mant.pop_back();
  }
  const bool neg = ex[0] == '-';
  std::size_t i = (ex[0] == '-' || ex[0] == '+') ? 1 : 0;
  while (i + 1 < ex.size() && ex[i] == '0') ++i;
  return mant + "e" + (neg ? "-" : "") + ex.substr(i);
}

// A value with its unit, in the unit a person would write (mm for beads, G for fields).
std::string show(double v, Dim d, int sig = 3) {
  switch (d) {
    case Dim::length:
      if (std::fabs(v) < 0.1 && v != 0.0) return num(v * 1e3, sig) + " mm";
      return num(v, sig) + " m";
    case Dim::field:
      if (std::fabs(v) < 1.0 && v != 0.0) return num(v * 1e4, sig) + " G";
      return num(v, sig) + " T";
    case Dim::field_rate:
      if (std::fabs(v) < 1.0 && v != 0.0) return num(v * 1e4, sig) + " G/s";
      return num(v, sig) + " T/s";
    case Dim::none: return num(v, sig);
    default: return num(v, sig) + " " + si_unit(d);
  }
}

// Exact form for resolved_yaml: the shortest text that reads back as the same double
// (std::to_chars; as exact as "%.17g", without its noise: 0.06, not 0.059999999999999998).
std::string exact(double v) {
  char buf[64];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, ptr);
}

// ---------------------------------------------------------------------------------------
// Ranges

struct Range {
  double lo = -kInf, hi = kInf;
  bool lo_open = false, hi_open = false;
  bool contains(double v) const {
    if (lo_open ? !(v > lo) : !(v >= lo)) return false;
    if (hi_open ? !(v < hi) : !(v <= hi)) return false;
    return true;
  }
  bool unbounded() const { return lo == -kInf && hi == kInf; }
  std::string describe(Dim d) const {
    if (hi == kInf) return std::string("must be ") + (lo_open ? "> " : ">= ") + show(lo, d, 4);
    if (lo == -kInf) return std::string("must be ") + (hi_open ? "< " : "<= ") + show(hi, d, 4);
    return std::string("must be in ") + (lo_open ? "(" : "[") + num(lo, 4) + ", " + num(hi, 4) + (hi_open ? ")" : "]") +
           (d == Dim::none ? "" : " " + si_unit(d));
  }
};
constexpr Range any() { return Range{}; }
constexpr Range gt(double v) { return Range{v, kInf, true, false}; }
constexpr Range ge(double v) { return Range{v, kInf, false, false}; }
constexpr Range within(double lo, double hi, bool lo_open, bool hi_open) { return Range{lo, hi, lo_open, hi_open}; }

// ---------------------------------------------------------------------------------------
// The key tables

/// An enum field seen as an index into names; get returns -1 for a value with no name.
template <class S>
struct Choice {
  int (*get)(const S&);
  void (*set)(S&, int);
  std::vector<std::string> names;
};

/// Accessor of a field of type T of S (a wrapper: GCC 12 chokes on bare function pointers in a variant here).
template <class S, class T>
struct Acc {
  T& (*get)(S&);
  T& operator()(S& s) const { return get(s); }
};
template <class S, class F>
auto acc(F f) {
  using T = std::remove_reference_t<decltype(f(std::declval<S&>()))>;
  return Acc<S, T>{+f};
}

template <class S>
using Ref = std::variant<Acc<S, double>,                   // real quantity
                         Acc<S, bool>,                     // boolean
                         Acc<S, int>,                      // integer
                         Acc<S, std::uint64_t>,            // unsigned 64-bit integer
                         Acc<S, std::string>,              // text
                         Acc<S, std::vector<double>>,      // list of quantities
                         Choice<S>,                        // enumeration
                         Acc<S, std::vector<FieldPoint>>,  // field schedule
                         Acc<S, std::vector<ViewSpec>>,    // views
                         Acc<S, std::vector<FilmSpec>>>;   // films

enum class Flag { none, path, any_dim, color, colormap, filename };

template <class S>
struct Key {
  Key(std::string n, Dim d, Range r, Ref<S> f, std::vector<std::size_t> l = std::vector<std::size_t>(),
      Flag fl = Flag::none)
      : name(std::move(n)), dim(d), range(r), ref(f), lens(std::move(l)), flag(fl) {}
  std::string name;               ///< dotted key, relative to the struct (views: "width")
  Dim dim;                        ///< dimension of the value (of each element of a list)
  Range range;                    ///< allowed values of a number
  Ref<S> ref;                     ///< the field
  std::vector<std::size_t> lens;  ///< allowed lengths of a list (empty = any)
  Flag flag;                      ///< extra rule (path, colour, colour map, file stem, any dimension)
};

#define MB_REF(expr) acc<S>([](S & s) -> auto& { return s.expr; })
#define MB_CHOICE(expr, ...)                                               \
  Choice<S> {                                                              \
    +[](const S& s) { return static_cast<int>(s.expr); },                  \
        +[](S& s, int v) { s.expr = static_cast<decltype(s.expr)>(v); }, { \
      __VA_ARGS__                                                          \
    }                                                                      \
  }

const std::vector<Key<Params>>& params_table() {
  using S = Params;
  constexpr double pi = constants::pi;
  static const std::vector<Key<Params>> t = {
      {"bead.diameter", Dim::length, gt(0), MB_REF(bead.diameter)},
      {"bead.density", Dim::density, gt(0), MB_REF(bead.density)},
      {"cell.lx", Dim::length, gt(0), MB_REF(cell.lx)},
      {"cell.ly", Dim::length, gt(0), MB_REF(cell.ly)},
      {"cell.h", Dim::length, gt(0), MB_REF(cell.h)},
      {"cell.sandpaper_thickness", Dim::length, ge(0), MB_REF(cell.sandpaper_thickness)},
      {"cell.periodic", Dim::none, any(), MB_REF(cell.periodic)},
      {"cell.frequency", Dim::frequency, gt(0), MB_REF(cell.frequency)},
      {"cell.gamma", Dim::none, ge(0), MB_REF(cell.gamma)},
      {"cell.phase", Dim::angle, any(), MB_REF(cell.phase)},
      {"contact.k_n", Dim::stiffness, gt(0), MB_REF(contact.k_n)},
      {"contact.e_bead", Dim::none, within(0, 1, true, false), MB_REF(contact.e_bead)},
      {"contact.e_floor", Dim::none, within(0, 1, true, false), MB_REF(contact.e_floor)},
      {"contact.e_lid", Dim::none, within(0, 1, true, false), MB_REF(contact.e_lid)},
      {"contact.e_side", Dim::none, within(0, 1, true, false), MB_REF(contact.e_side)},
      {"contact.mu", Dim::none, ge(0), MB_REF(contact.mu)},
      {"contact.k_t", Dim::viscous, ge(0), MB_REF(contact.k_t)},
      {"contact.floor_tilt_max", Dim::angle, within(0, pi / 2, false, true), MB_REF(contact.floor_tilt_max)},
      {"contact.floor_damping", Dim::none, any(), MB_CHOICE(contact.floor_damping, "normal", "vertical", "relative")},
      {"contact.wall_mass", Dim::none, any(), MB_CHOICE(contact.wall_mass, "bead", "pair")},
      {"contact.floor_tilt", Dim::none, any(), MB_CHOICE(contact.floor_tilt, "cap", "angle")},
      {"contact.gamma_n", Dim::viscous, ge(0), MB_REF(contact.gamma_n)},
      {"contact.lid_friction", Dim::none, any(), MB_REF(contact.lid_friction)},
      {"field.points", Dim::field, any(), MB_REF(field.points)},
      {"magnetic.chi", Dim::none, any(), MB_REF(magnetic.chi)},
      {"magnetic.cutoff", Dim::length, ge(0), MB_REF(magnetic.cutoff)},
      {"magnetic.far_every", Dim::none, within(0, 100000, false, false), MB_REF(magnetic.far_every)},
      {"magnetic.near_every", Dim::none, within(0, 100000, false, false), MB_REF(magnetic.near_every)},
      {"magnetic.near_cutoff", Dim::length, ge(0), MB_REF(magnetic.near_cutoff)},
      {"magnetic.switch_width", Dim::length, gt(0), MB_REF(magnetic.switch_width)},
      {"magnetic.precision", Dim::none, any(), MB_CHOICE(magnetic.precision, "double", "single")},
      {"magnetic.tail", Dim::none, any(), MB_CHOICE(magnetic.tail, "none", "mean_field")},
      {"magnetic.far_precision", Dim::none, any(), MB_CHOICE(magnetic.far_precision, "double", "single")},
      {"run.dt", Dim::time, gt(0), MB_REF(run.dt)},
      {"run.duration", Dim::time, gt(0), MB_REF(run.duration)},
      {"run.gravity", Dim::accel, ge(0), MB_REF(run.gravity)},
      {"run.seed", Dim::none, any(), MB_REF(run.seed)},
      {"run.threads", Dim::none, ge(0), MB_REF(run.threads)},
      {"neighbour.skin", Dim::length, ge(0), MB_REF(neighbour.skin)},
      {"neighbour.far_skin", Dim::length, ge(0), MB_REF(neighbour.far_skin)},
      {"neighbour.sort", Dim::none, any(), MB_REF(neighbour.sort)},
      {"init.kind", Dim::none, any(), MB_CHOICE(init.kind, "random", "lattice", "file", "idealized")},
      {"init.n", Dim::none, ge(1), MB_REF(init.n)},
      {"init.file", Dim::none, any(), MB_REF(init.file), {}, Flag::path},
      {"init.speed", Dim::speed, ge(0), MB_REF(init.speed)},
      {"init.n_x", Dim::none, ge(1), MB_REF(init.n_x)},
      {"init.n_y", Dim::none, ge(1), MB_REF(init.n_y)},
      {"init.phi", Dim::none, within(0, 0.9069, true, false), MB_REF(init.phi)},
      {"output.observables_interval", Dim::time, ge(0), MB_REF(output.observables_interval)},
      {"output.snapshot_interval", Dim::time, ge(0), MB_REF(output.snapshot_interval)},
      {"output.checkpoint_interval", Dim::time, ge(0), MB_REF(output.checkpoint_interval)},
      {"output.checkpoint_wall_interval", Dim::time, ge(0), MB_REF(output.checkpoint_wall_interval)},
      {"output.snapshot_forces", Dim::none, any(), MB_REF(output.snapshot_forces)},
      {"output.central_fraction", Dim::none, within(0, 1, true, false), MB_REF(output.central_fraction)},
      {"output.max_overlap", Dim::none, within(0, 1, true, false), MB_REF(max_overlap)},
      {"output.gl", Dim::none, any(), MB_CHOICE(output.gl, "osmesa", "egl")},
      {"output.views", Dim::none, any(), MB_REF(output.views)},
      {"output.films", Dim::none, any(), MB_REF(output.films)},
      {"analysis.window", Dim::time, ge(0), MB_REF(analysis.window)},
      {"analysis.interval", Dim::time, gt(0), MB_REF(analysis.interval)},
      {"analysis.velocity_pdf", Dim::none, any(), MB_REF(analysis.velocity_pdf)},
      {"analysis.velocity_interval", Dim::time, gt(0), MB_REF(analysis.velocity_interval)},
      {"analysis.velocity_central", Dim::none, any(), MB_REF(analysis.velocity_central)},
      {"analysis.velocity_bin", Dim::speed, gt(0), MB_REF(analysis.velocity_bin)},
      {"analysis.velocity_max", Dim::speed, gt(0), MB_REF(analysis.velocity_max)},
      {"analysis.structure", Dim::none, any(), MB_REF(analysis.structure)},
      {"analysis.g_rho", Dim::none, any(), MB_REF(analysis.g_rho)},
      {"analysis.g_rho_max", Dim::length, gt(0), MB_REF(analysis.g_rho_max)},
      {"analysis.g_rho_bin", Dim::length, gt(0), MB_REF(analysis.g_rho_bin)},
      {"analysis.theta", Dim::none, any(), MB_REF(analysis.theta)},
      {"analysis.theta_bin", Dim::angle, within(0, pi, true, false), MB_REF(analysis.theta_bin)},
      {"analysis.contact_tol", Dim::none, within(0, 0.5, false, false), MB_REF(analysis.contact_tol)},
  };
  return t;
}

const std::vector<Key<ViewSpec>>& view_table() {
  using S = ViewSpec;
  static const std::vector<Key<ViewSpec>> t = {
      {"name", Dim::none, any(), MB_REF(name), {}, Flag::filename},
      {"view", Dim::none, any(), MB_CHOICE(view, "top", "side", "perspective")},
      {"side_axis", Dim::none, any(),
       Choice<S>{+[](const S& s) { return s.side_axis == 'x'   ? 0
                                          : s.side_axis == 'y' ? 1
                                                               : -1; },
                 +[](S& s, int v) { s.side_axis = v == 0 ? 'x' : 'y'; },
                 {"x", "y"}}},
      {"width", Dim::none, within(1, 16384, false, false), MB_REF(width)},
      {"height", Dim::none, within(1, 16384, false, false), MB_REF(height)},
      {"crop", Dim::length, any(), MB_REF(crop), {0, 4}},
      {"slab", Dim::length, any(), MB_REF(slab), {0, 2}},
      {"color_by", Dim::none, any(), MB_CHOICE(color_by, "height", "fixed", "domain", "chain", "speed", "field")},
      {"field", Dim::none, any(), MB_REF(field)},
      {"color", Dim::none, any(), MB_REF(color), {}, Flag::color},
      {"color_range", Dim::none, any(), MB_REF(color_range), {0, 2}, Flag::any_dim},
      {"colormap", Dim::none, any(), MB_REF(colormap), {}, Flag::colormap},
      {"background", Dim::none, any(), MB_REF(background), {}, Flag::color},
      {"antialias", Dim::none, within(0, 64, false, false), MB_REF(antialias)},
      {"colorbar", Dim::none, any(), MB_REF(colorbar)},
      {"scalebar", Dim::none, any(), MB_REF(scalebar)},
      {"overlay", Dim::none, any(), MB_REF(overlay)},
      {"interval", Dim::time, gt(0), MB_REF(interval)},
      {"png", Dim::none, any(), MB_REF(png)},
      {"mp4", Dim::none, any(), MB_REF(mp4)},
      {"fps", Dim::frequency, gt(0), MB_REF(fps)},
      {"quality", Dim::none, within(0, 51, false, false), MB_REF(quality)},
  };
  return t;
}

// A film's own keys (output.films[i]); its panels: list holds maps of film_panel_table()
// keys plus view: (a map of view_table() keys) or chart: (a map of chart_table() keys).
const std::vector<Key<FilmSpec>>& film_table() {
  using S = FilmSpec;
  static const std::vector<Key<FilmSpec>> t = {
      {"name", Dim::none, any(), MB_REF(name), {}, Flag::filename},
      {"width", Dim::none, within(0, 16384, false, false), MB_REF(width)},
      {"height", Dim::none, within(0, 16384, false, false), MB_REF(height)},
      {"columns", Dim::none, within(1, 64, false, false), MB_REF(columns)},
      {"padding", Dim::none, within(0, 1000, false, false), MB_REF(padding)},
      {"font_size", Dim::none, within(6, 400, false, false), MB_REF(font_size)},
      {"background", Dim::none, any(), MB_REF(background), {}, Flag::color},
      {"interval", Dim::time, gt(0), MB_REF(interval)},
      {"png", Dim::none, any(), MB_REF(png)},
      {"mp4", Dim::none, any(), MB_REF(mp4)},
      {"fps", Dim::frequency, gt(0), MB_REF(fps)},
      {"quality", Dim::none, within(0, 51, false, false), MB_REF(quality)},
  };
  return t;
}

const std::vector<Key<FilmPanel>>& film_panel_table() {
  using S = FilmPanel;
  static const std::vector<Key<FilmPanel>> t = {
      {"label", Dim::none, any(), MB_REF(label)},
      {"row_span", Dim::none, within(1, 64, false, false), MB_REF(row_span)},
      {"column_span", Dim::none, within(1, 64, false, false), MB_REF(column_span)},
  };
  return t;
}

const std::vector<Key<ChartSpec>>& chart_table() {
  using S = ChartSpec;
  static const std::vector<Key<ChartSpec>> t = {
      {"column", Dim::none, any(), MB_REF(column)},
      {"width", Dim::none, within(16, 16384, false, false), MB_REF(width)},
      {"height", Dim::none, within(16, 16384, false, false), MB_REF(height)},
      {"range", Dim::none, any(), MB_REF(range), {0, 2}, Flag::any_dim},
      {"color", Dim::none, any(), MB_REF(color), {}, Flag::color},
  };
  return t;
}

// A panel spec's own keys (load_panel_spec()); its panels: list holds maps of
// panel_item_table() keys plus view:, a map of view_table() keys.
const std::vector<Key<PanelSpec>>& panel_table() {
  using S = PanelSpec;
  static const std::vector<Key<PanelSpec>> t = {
      {"output", Dim::none, any(), MB_REF(output), {}, Flag::path},
      {"columns", Dim::none, ge(1), MB_REF(columns)},
      {"padding", Dim::none, within(0, 1000, false, false), MB_REF(padding)},
      {"font_size", Dim::none, within(4, 400, false, false), MB_REF(font_size)},
      {"background", Dim::none, any(), MB_REF(background), {}, Flag::color},
      {"gl", Dim::none, any(), MB_CHOICE(gl, "osmesa", "egl")},
  };
  return t;
}

const std::vector<Key<PanelItem>>& panel_item_table() {
  using S = PanelItem;
  static const std::vector<Key<PanelItem>> t = {
      {"snapshot", Dim::none, any(), MB_REF(snapshot), {}, Flag::path},
      {"label", Dim::none, any(), MB_REF(label)},
  };
  return t;
}

#undef MB_REF
#undef MB_CHOICE

// Keys accepted in a scene that are not fields: the two short forms of field.points.
const std::vector<std::string>& alias_keys() {
  static const std::vector<std::string> a = {"field.b", "field.ramp"};
  return a;
}
const std::vector<std::string> kRampKeys = {"rate", "to", "start", "from"};

template <class S>
const Key<S>* find_key(const std::vector<Key<S>>& table, std::string_view name) {
  for (const auto& k : table)
    if (k.name == name) return &k;
  return nullptr;
}

std::vector<std::string> section_names() {
  std::vector<std::string> out;
  for (const auto& k : params_table()) {
    const std::string sec = k.name.substr(0, k.name.find('.'));
    if (std::find(out.begin(), out.end(), sec) == out.end()) out.push_back(sec);
  }
  return out;
}

bool is_known_dotted(const std::string& key) {
  return find_key(params_table(), key) ||
         std::find(alias_keys().begin(), alias_keys().end(), key) != alias_keys().end();
}

// ---------------------------------------------------------------------------------------
// Did you mean

// Optimal-string-alignment distance: insertions, deletions, substitutions and swaps of
// two neighbours ("nmae" -> "name") each count one.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

// Best candidate within a tolerance that grows with the length of the word.
std::optional<std::string> closest(const std::string& word, const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  const std::size_t tol = std::max<std::size_t>(2, word.size() / 4);
  if (best && best_d <= tol && best_d < word.size()) return best;
  return std::nullopt;
}

std::vector<std::string> all_dotted() {
  std::vector<std::string> v;
  for (const auto& k : params_table()) v.push_back(k.name);
  for (const auto& a : alias_keys()) v.push_back(a);
  return v;
}

// "unknown key" message for a dotted key, with a suggestion: a close spelling of a field of
// the same section, else the same field name in another section (cell.mu -> contact.mu),
// else a close spelling of the whole dotted key (contct.mu -> contact.mu).
std::string unknown_key_message(const std::string& dotted) {
  std::string msg = "unknown key";
  const auto dot = dotted.find('.');
  const std::string sec = dot == std::string::npos ? "" : dotted.substr(0, dot);
  const std::string field = dot == std::string::npos ? dotted : dotted.substr(dot + 1);
  std::optional<std::string> best;
  {
    std::size_t best_d = std::numeric_limits<std::size_t>::max();
    for (const auto& c : all_dotted()) {
      if (c.substr(0, c.find('.')) != sec) continue;
      const std::size_t d = edit_distance(field, c.substr(c.find('.') + 1));
      if (d < best_d) {
        best_d = d;
        best = c;
      }
    }
    if (best_d > std::max<std::size_t>(1, field.size() / 3)) best.reset();
  }
  if (!best)
    for (const auto& c : all_dotted())
      if (c.substr(c.find('.') + 1) == field) best = c;
  if (!best) best = closest(dotted, all_dotted());
  if (best) msg += "; did you mean `" + *best + "`?";
  return msg;
}

std::string unknown_word_message(const std::string& what, const std::string& word,
                                 const std::vector<std::string>& candidates, const std::string& prefix) {
  std::string msg = "unknown " + what;
  if (auto best = closest(word, candidates)) msg += "; did you mean `" + prefix + *best + "`?";
  return msg;
}

std::string one_of(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
  return s;
}

// ---------------------------------------------------------------------------------------
// Origins and the loader's state

struct Origin {
  std::string file;
  int line = 0;
  int col = 0;
};

/// A value that cannot be converted; node locates it (null node: the caller's origin).
struct ValueError {
  std::string message;
  YAML::Node node;
};

/// One assignment of a dotted key, from the file or from --set.
struct Assign {
  std::string key;
  YAML::Node value;
  Origin key_at;    ///< where the key is written
  Origin value_at;  ///< where the value is written
  bool from_set = false;
};

struct Loader {
  std::string name;                // scene name for diagnostics
  std::string doc = "a scene";     // what the file is, for messages
  std::filesystem::path base_dir;  // directory that relative paths of the file resolve against
  std::vector<Diagnostic> diags;
  std::map<std::string, Origin> origins;  // dotted key -> where its value came from
  std::set<std::string> failed;           // keys whose value could not be converted
  bool sweep_mode = false;                // the top-level sweep: section is read by load_sweep()

  void error(const Origin& o, const std::string& key, const std::string& msg) {
    diags.push_back(Diagnostic{o.file, o.line, o.col, key, msg});
  }

  // Origin of a node of the scene file (marks are 0-based), or fallback when it has none.
  Origin at(const YAML::Node& n, const Origin& fallback, bool from_set) const {
    if (from_set || !n.IsDefined() || n.IsNull()) return fallback;
    const YAML::Mark m = n.Mark();
    if (m.line < 0) return fallback;
    return Origin{fallback.file, m.line + 1, m.column + 1};
  }
};

// ---------------------------------------------------------------------------------------
// Scalar conversions; each throws ValueError

std::string kind_of(const YAML::Node& n) {
  if (n.IsMap()) return "a map";
  if (n.IsSequence()) return "a list";
  if (n.IsNull()) return "nothing";
  return "a scalar";
}

std::string expect_of(Dim d) {
  if (d == Dim::none) return "a number";
  return "a " + dim_name(d) + " such as " + dim_example(d);
}

const std::string& scalar(const YAML::Node& n, const std::string& expected) {
  if (!n.IsDefined() || n.IsNull()) throw ValueError{"missing value (expected " + expected + ")", {}};
  if (!n.IsScalar()) throw ValueError{"expected " + expected + ", got " + kind_of(n), n};
  return n.Scalar();
}

double read_real(const YAML::Node& n, Dim d) {
  const std::string& s = scalar(n, expect_of(d));
  try {
    return parse_quantity(s, d);
  } catch (const UnitError& e) {
    throw ValueError{e.what(), n};
  }
}

bool read_bool(const YAML::Node& n) {
  const std::string& s = scalar(n, "true or false");
  static const std::vector<std::string> yes = {"true", "True", "TRUE", "yes", "Yes", "YES", "on", "On", "ON"};
  static const std::vector<std::string> no = {"false", "False", "FALSE", "no", "No", "NO", "off", "Off", "OFF"};
  if (std::find(yes.begin(), yes.end(), s) != yes.end()) return true;
  if (std::find(no.begin(), no.end(), s) != no.end()) return false;
  throw ValueError{"expected true or false, got \"" + s + "\"", n};
}

template <class T>
T read_integer(const YAML::Node& n) {
  const std::string& s = scalar(n, "an integer");
  std::string_view v = s;
  while (!v.empty() && (v.front() == ' ' || v.front() == '\t')) v.remove_prefix(1);
  while (!v.empty() && (v.back() == ' ' || v.back() == '\t')) v.remove_suffix(1);
  if (!v.empty() && v.front() == '+') v.remove_prefix(1);
  T out{};
  auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
  if (ec == std::errc::result_out_of_range) throw ValueError{"\"" + s + "\" is out of range", n};
  if (ec != std::errc() || ptr != v.data() + v.size() || v.empty()) {
    if (std::is_unsigned_v<T> && !v.empty() && v.front() == '-')
      throw ValueError{"expected a non-negative integer, got \"" + s + "\"", n};
    throw ValueError{"expected an integer, got \"" + s + "\"", n};
  }
  return out;
}

int read_choice(const YAML::Node& n, const std::vector<std::string>& names) {
  const std::string& s = scalar(n, "one of " + one_of(names));
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == s) return static_cast<int>(i);
  std::string msg = "unknown value \"" + s + "\", expected one of " + one_of(names);
  if (auto best = closest(s, names)) msg += "; did you mean `" + *best + "`?";
  throw ValueError{msg, n};
}

std::string read_text(const YAML::Node& n) {
  if (n.IsDefined() && n.IsNull()) return "";
  return scalar(n, "a string");
}

// ---------------------------------------------------------------------------------------
// Walking maps: every pair, scalar keys only, duplicates reported

template <class Fn>
void for_each_pair(Loader& L, const YAML::Node& map, const std::string& prefix, const Origin& file_origin,
                   bool from_set, Fn&& fn) {
  std::map<std::string, int> seen;  // key -> first line
  for (auto it = map.begin(); it != map.end(); ++it) {
    const YAML::Node k = it->first;  // copies: operator-> returns a temporary proxy
    const YAML::Node v = it->second;
    const Origin ko = L.at(k, file_origin, from_set);
    if (!k.IsScalar()) {
      L.error(ko, prefix.empty() ? "" : prefix.substr(0, prefix.size() - 1),
              "keys must be plain names, got " + kind_of(k));
      continue;
    }
    const std::string key = k.Scalar();
    auto [pos, fresh] = seen.emplace(key, ko.line);
    if (!fresh) {
      L.error(ko, prefix + key,
              "duplicate key" +
                  (pos->second > 0 ? " (first given on line " + std::to_string(pos->second) + ")" : std::string()) +
                  "; YAML keeps only one of them");
      continue;
    }
    Origin vo = L.at(v, ko, from_set);
    fn(key, k, v, ko, vo);
  }
}

// Adds the assignments of one section map (cell: {h: ..., lx: ...}).
void collect_section(Loader& L, const std::string& sec, const YAML::Node& v, const Origin& where, bool from_set,
                     std::vector<Assign>& out) {
  if (v.IsNull()) return;  // "cell:" with nothing under it
  if (!v.IsMap()) {
    L.error(where, sec, "expected a map of " + sec + " keys, got " + kind_of(v));
    return;
  }
  for_each_pair(
      L, v, sec + ".", where, from_set,
      [&](const std::string& key, const YAML::Node&, const YAML::Node& val, const Origin& ko, const Origin& vo) {
        const std::string dotted = sec + "." + key;
        if (!is_known_dotted(dotted)) {
          L.error(ko, dotted, unknown_key_message(dotted));
          return;
        }
        out.push_back(Assign{dotted, val, ko, vo, from_set});
      });
}

// Adds the assignments of a whole document (the file, or one --set of a section).
void collect_root(Loader& L, const YAML::Node& root, const Origin& file_origin, bool from_set,
                  std::vector<Assign>& out) {
  const auto sections = section_names();
  for_each_pair(
      L, root, "", file_origin, from_set,
      [&](const std::string& key, const YAML::Node&, const YAML::Node& val, const Origin& ko, const Origin& vo) {
        if (std::find(sections.begin(), sections.end(), key) != sections.end()) {
          collect_section(L, key, val, vo, from_set, out);
        } else if (key == "sweep") {
          // Each variant of a sweep is one scene; only `magbeads sweep` expands them.
          if (!L.sweep_mode)
            L.error(ko, key,
                    "this scene is a sweep (a list of values per key); run it with `magbeads sweep " +
                        (L.name.empty() ? std::string("SCENE.yaml") : L.name) + " -o DIR`");
        } else if (key.find('.') != std::string::npos && is_known_dotted(key)) {
          out.push_back(Assign{key, val, ko, vo, from_set});  // "cell.h: 2 mm" at the top
        } else if (key.find('.') != std::string::npos) {
          L.error(ko, key, unknown_key_message(key));
        } else if (closest(key, sections)) {
          L.error(ko, key, unknown_word_message("section", key, sections, ""));
        } else {
          // A field written at the top ("h: 2 mm"): name its section if it has one.
          std::string msg = "unknown section";
          for (const auto& c : all_dotted())
            if (c.substr(c.find('.') + 1) == key) {
              msg += "; did you mean `" + c + "`? (keys belong in their section)";
              break;
            }
          L.error(ko, key, msg);
        }
      });
}

// ---------------------------------------------------------------------------------------
// Applying values to fields

std::string resolve_path(const std::string& file, const std::filesystem::path& base) {
  if (file.empty()) return file;
  std::filesystem::path p(file);
  if (p.is_relative()) p = base / p;
  std::error_code ec;
  auto abs = std::filesystem::absolute(p, ec);
  if (!ec) p = abs;
  return p.lexically_normal().string();
}

std::vector<double> read_reals(Loader& L, const YAML::Node& n, Dim d, bool any_dim,
                               const std::vector<std::size_t>& lens, const std::string& key, const Origin& where,
                               bool from_set, bool& ok) {
  std::vector<double> out;
  if (n.IsNull()) return out;
  if (!n.IsSequence())
    throw ValueError{"expected a list such as [" +
                         std::string(lens.size() > 1 && lens[1] == 4 ? "0, 0, 10 mm, 10 mm" : "0, 1") + "], got " +
                         kind_of(n),
                     n};
  std::optional<Dim> seen_dim;
  std::size_t i = 0;
  for (const auto& e : n) {
    const Origin eo = L.at(e, where, from_set);
    try {
      if (any_dim) {
        const std::string& s = scalar(e, "a number or quantity");
        Quantity q;
        try {
          q = parse_quantity_any(s);
        } catch (const UnitError& u) {
          throw ValueError{u.what(), e};
        }
        if (q.has_unit) {
          if (seen_dim && *seen_dim != q.dim)
            throw ValueError{
                "\"" + s + "\" has dimension " + dim_name(q.dim) + ", the other end has " + dim_name(*seen_dim), e};
          seen_dim = q.dim;
        }
        out.push_back(q.value);
      } else {
        out.push_back(read_real(e, d));
      }
    } catch (const ValueError& ve) {
      L.error(ve.node.IsDefined() ? L.at(ve.node, eo, from_set) : eo, key + "[" + std::to_string(i) + "]", ve.message);
      ok = false;
    }
    ++i;
  }
  if (!lens.empty() && std::find(lens.begin(), lens.end(), out.size()) == lens.end() && ok) {
    std::string want;
    for (std::size_t j = 0; j < lens.size(); ++j) want += (j ? " or " : "") + std::to_string(lens[j]);
    L.error(where, key, "expected a list of " + want + " values, got " + std::to_string(n.size()));
    ok = false;
  }
  return out;
}

std::vector<ViewSpec> read_views(Loader& L, const YAML::Node& n, const std::string& key, const Origin& where,
                                 bool from_set, bool& ok);
std::vector<FilmSpec> read_films(Loader& L, const YAML::Node& n, const std::string& key, const Origin& where,
                                 bool from_set, bool& ok);

// Converts one value into the field of key k of s.  Errors become diagnostics; ok is
// cleared when any part fails.  dotted is the full key for diagnostics.
template <class S>
void apply_value(Loader& L, const Key<S>& k, S& s, const YAML::Node& v, const std::string& dotted, const Origin& where,
                 bool from_set, const std::filesystem::path& base) {
  bool ok = true;
  L.origins[dotted] = where;
  try {
    std::visit(
        [&](auto&& ref) {
          using R = std::decay_t<decltype(ref)>;
          if constexpr (std::is_same_v<R, Acc<S, double>>) {
            ref(s) = read_real(v, k.dim);
          } else if constexpr (std::is_same_v<R, Acc<S, bool>>) {
            ref(s) = read_bool(v);
          } else if constexpr (std::is_same_v<R, Acc<S, int>>) {
            ref(s) = read_integer<int>(v);
          } else if constexpr (std::is_same_v<R, Acc<S, std::uint64_t>>) {
            ref(s) = read_integer<std::uint64_t>(v);
          } else if constexpr (std::is_same_v<R, Acc<S, std::string>>) {
            std::string text = read_text(v);
            if (k.flag == Flag::path) text = resolve_path(text, base);
            ref(s) = text;
          } else if constexpr (std::is_same_v<R, Acc<S, std::vector<double>>>) {
            auto vals = read_reals(L, v, k.dim, k.flag == Flag::any_dim, k.lens, dotted, where, from_set, ok);
            if (ok) ref(s) = vals;
          } else if constexpr (std::is_same_v<R, Choice<S>>) {
            ref.set(s, read_choice(v, ref.names));
          } else if constexpr (std::is_same_v<R, Acc<S, std::vector<FieldPoint>>>) {
            if (v.IsNull()) throw ValueError{"missing value (expected a list of [t, B] pairs)", {}};
            if (!v.IsSequence())
              throw ValueError{"expected a list of [t, B] pairs such as [[0 s, 0 G], [10 s, 300 G]], got " + kind_of(v),
                               v};
            std::vector<FieldPoint> pts;
            std::size_t i = 0;
            for (const auto& e : v) {
              const Origin eo = L.at(e, where, from_set);
              const std::string ek = dotted + "[" + std::to_string(i++) + "]";
              L.origins[ek] = eo;
              try {
                if (!e.IsSequence() || e.size() != 2)
                  throw ValueError{"expected a [t, B] pair such as [10 s, 300 G], got " +
                                       (e.IsSequence() ? "a list of " + std::to_string(e.size()) : kind_of(e)),
                                   e};
                pts.push_back(FieldPoint{read_real(e[0], Dim::time), read_real(e[1], Dim::field)});
              } catch (const ValueError& ve) {
                L.error(ve.node.IsDefined() ? L.at(ve.node, eo, from_set) : eo, ek, ve.message);
                ok = false;
              }
            }
            if (ok) ref(s) = pts;
          } else if constexpr (std::is_same_v<R, Acc<S, std::vector<ViewSpec>>>) {
            auto views = read_views(L, v, dotted, where, from_set, ok);
            if (ok) ref(s) = views;
          } else if constexpr (std::is_same_v<R, Acc<S, std::vector<FilmSpec>>>) {
            auto films = read_films(L, v, dotted, where, from_set, ok);
            if (ok) ref(s) = films;
          }
        },
        k.ref);
  } catch (const ValueError& ve) {
    L.error(ve.node.IsDefined() ? L.at(ve.node, where, from_set) : where, dotted, ve.message);
    ok = false;
  }
  if (!ok) L.failed.insert(dotted);
}

// Reads one view, a map of view_table() keys, into vs (scenes' output.views[i], panels'
// view); false, with a diagnostic at key, when it is not a map.  where locates keys that
// have no mark of their own.
bool read_view(Loader& L, const YAML::Node& e, const std::string& key, const Origin& where, bool from_set,
               ViewSpec& vs) {
  const Origin eo = L.at(e, where, from_set);
  if (!e.IsMap()) {
    L.error(eo, key, "expected a map of view keys such as {name: top, view: top}, got " + kind_of(e));
    return false;
  }
  std::vector<std::string> names;
  for (const auto& k : view_table()) names.push_back(k.name);
  L.origins[key] = eo;
  for_each_pair(
      L, e, key + ".", where, from_set,
      [&](const std::string& field, const YAML::Node&, const YAML::Node& val, const Origin& ko, const Origin& vo) {
        const auto* k = find_key(view_table(), field);
        if (!k) {
          L.error(ko, key + "." + field, unknown_word_message("view key", field, names, key + "."));
          return;
        }
        // A field that fails is reported and keeps its default (its key is in
        // L.failed, so validate() does not blame it again); the others still count.
        apply_value(L, *k, vs, val, key + "." + field, vo, from_set, {});
      });
  return true;
}

std::vector<ViewSpec> read_views(Loader& L, const YAML::Node& n, const std::string& key, const Origin& where,
                                 bool from_set, bool& ok) {
  std::vector<ViewSpec> out;
  if (n.IsNull()) return out;
  if (!n.IsSequence())
    throw ValueError{"expected a list of views (maps such as {name: top, view: top}), got " + kind_of(n), n};
  std::size_t i = 0;
  for (const auto& e : n) {
    ViewSpec vs;
    if (!read_view(L, e, key + "[" + std::to_string(i++) + "]", where, from_set, vs)) {
      ok = false;
      continue;
    }
    out.push_back(vs);
  }
  return out;
}

// Reads a map of table's keys into obj (a film, a film's panel, a chart); what names the keys
// in messages; skip lists keys the caller reads itself (given to it through `other`).  False,
// with a diagnostic at key, when the node is not a map.
template <class S, class Other>
bool read_map(Loader& L, const YAML::Node& e, const std::string& key, const Origin& where, bool from_set,
              const std::vector<Key<S>>& table, const std::string& what, std::initializer_list<const char*> skip,
              S& obj, Other&& other) {
  const Origin eo = L.at(e, where, from_set);
  std::vector<std::string> names;
  for (const auto& k : table) names.push_back(k.name);
  for (const char* m : skip) names.emplace_back(m);
  if (!e.IsMap()) {
    L.error(eo, key, "expected a map of " + what + " keys (" + one_of(names) + "), got " + kind_of(e));
    return false;
  }
  L.origins[key] = eo;
  for_each_pair(
      L, e, key + ".", where, from_set,
      [&](const std::string& field, const YAML::Node&, const YAML::Node& val, const Origin& ko, const Origin& vo) {
        if (std::find(skip.begin(), skip.end(), field) != skip.end()) {
          other(field, val, ko, vo);
          return;
        }
        const auto* k = find_key(table, field);
        if (!k) {
          L.error(ko, key + "." + field, unknown_word_message(what + " key", field, names, key + "."));
          return;
        }
        apply_value(L, *k, obj, val, key + "." + field, vo, from_set, {});
      });
  return true;
}

// One panel of a film: film_panel_table() keys and exactly one of view: and chart:.
bool read_film_panel(Loader& L, const YAML::Node& e, const std::string& key, const Origin& where, bool from_set,
                     FilmPanel& fp) {
  int kinds = 0;
  const bool map = read_map(
      L, e, key, where, from_set, film_panel_table(), "film panel", {"view", "chart"}, fp,
      [&](const std::string& field, const YAML::Node& val, const Origin& ko, const Origin& vo) {
        if (++kinds > 1) L.error(ko, key + "." + field, "a panel is a view or a chart, not both");
        if (field == "view") {
          fp.kind = FilmPanel::Kind::view;
          if (!read_view(L, val, key + ".view", vo, from_set, fp.view)) L.failed.insert(key + ".view");
        } else {
          fp.kind = FilmPanel::Kind::chart;
          if (!read_map(L, val, key + ".chart", vo, from_set, chart_table(), "chart", {}, fp.chart, [](auto&&...) {}))
            L.failed.insert(key + ".chart");
        }
      });
  if (map && kinds == 0) L.error(L.at(e, where, from_set), key, "missing view: or chart: (what the panel draws)");
  return map;
}

std::vector<FilmSpec> read_films(Loader& L, const YAML::Node& n, const std::string& key, const Origin& where,
                                 bool from_set, bool& ok) {
  std::vector<FilmSpec> out;
  if (n.IsNull()) return out;
  if (!n.IsSequence())
    throw ValueError{
        "expected a list of films (maps such as {name: film, panels: [{view: {view: top}}]}), got " + kind_of(n), n};
  std::size_t i = 0;
  for (const auto& e : n) {
    FilmSpec film;
    const std::string fk = key + "[" + std::to_string(i++) + "]";
    bool has_panels = false;
    const bool map = read_map(
        L, e, fk, where, from_set, film_table(), "film", {"panels"}, film,
        [&](const std::string&, const YAML::Node& val, const Origin&, const Origin& vo) {
          has_panels = true;
          L.origins[fk + ".panels"] = vo;
          if (!val.IsSequence() || val.size() == 0) {
            L.error(vo, fk + ".panels",
                    "expected a non-empty list of panels such as [{view: {view: top}, label: top}, {chart: {column: "
                    "B_T}}], got " +
                        (val.IsSequence() ? std::string("an empty list") : kind_of(val)));
            ok = false;
            return;
          }
          std::size_t j = 0;
          for (const auto& pe : val) {
            FilmPanel fp;
            if (!read_film_panel(L, pe, fk + ".panels[" + std::to_string(j++) + "]", vo, from_set, fp)) ok = false;
            film.panels.push_back(fp);
          }
        });
    if (!map) {
      ok = false;
      continue;
    }
    if (!has_panels) {
      L.error(L.at(e, where, from_set), fk + ".panels", "missing (the views and charts the film shows)");
      ok = false;
    }
    out.push_back(film);
  }
  return out;
}

// field.b / field.ramp -> points.
std::vector<FieldPoint> field_from_b(Loader& L, const Assign& a, bool& ok) {
  try {
    return {FieldPoint{0.0, read_real(a.value, Dim::field)}};
  } catch (const ValueError& ve) {
    L.error(ve.node.IsDefined() ? L.at(ve.node, a.value_at, a.from_set) : a.value_at, a.key, ve.message);
    ok = false;
    return {};
  }
}

std::vector<FieldPoint> field_from_ramp(Loader& L, const Assign& a, bool& ok) {
  const YAML::Node& v = a.value;
  if (!v.IsMap()) {
    L.error(L.at(v, a.value_at, a.from_set), a.key,
            "expected a map such as {rate: 30 G/s, to: 300 G, start: 0 s}, got " + kind_of(v));
    ok = false;
    return {};
  }
  std::map<std::string, double> got;
  for_each_pair(
      L, v, a.key + ".", a.value_at, a.from_set,
      [&](const std::string& field, const YAML::Node&, const YAML::Node& val, const Origin& ko, const Origin& vo) {
        const std::string dotted = a.key + "." + field;
        if (std::find(kRampKeys.begin(), kRampKeys.end(), field) == kRampKeys.end()) {
          L.error(ko, dotted, unknown_word_message("ramp key (rate, to, start, from)", field, kRampKeys, a.key + "."));
          ok = false;
          return;
        }
        const Dim d = field == "rate" ? Dim::field_rate : field == "start" ? Dim::time : Dim::field;
        try {
          got[field] = read_real(val, d);
        } catch (const ValueError& ve) {
          L.error(ve.node.IsDefined() ? L.at(ve.node, vo, a.from_set) : vo, dotted, ve.message);
          ok = false;
        }
      });
  for (const char* req : {"rate", "to"}) {
    if (!got.count(req) && ok) {
      L.error(a.value_at, a.key,
              std::string("missing `") + req + "` (a ramp is {rate: 30 G/s, to: 300 G, start: 0 s})");
      ok = false;
    }
  }
  if (!ok) return {};
  const double rate = got["rate"], to = got["to"];
  const double start = got.count("start") ? got["start"] : 0.0;
  const double from = got.count("from") ? got["from"] : 0.0;
  if (!(rate > 0.0)) {
    L.error(a.value_at, a.key + ".rate",
            "must be > 0 (the direction of the ramp is given by from and to), got " + show(rate, Dim::field_rate));
    ok = false;
    return {};
  }
  if (to == from) {
    L.error(a.value_at, a.key + ".to",
            "equals the starting field " + show(from, Dim::field) + "; use field.b for a constant field");
    ok = false;
    return {};
  }
  return {FieldPoint{start, from}, FieldPoint{start + std::fabs(to - from) / rate, to}};
}

// ---------------------------------------------------------------------------------------
// Text checks

// Offset of the first byte that cannot be in a UTF-8 text file (NUL, C0 control other than
// tab/newline/return, malformed sequence), or npos.
std::size_t first_binary_byte(const std::string& s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') return i;
      if (c == 0x7f) return i;
      ++i;
      continue;
    }
    std::size_t len = 0;
    if ((c & 0xE0) == 0xC0 && c >= 0xC2)
      len = 2;
    else if ((c & 0xF0) == 0xE0)
      len = 3;
    else if ((c & 0xF8) == 0xF0 && c <= 0xF4)
      len = 4;
    else
      return i;
    if (i + len > s.size()) return i;
    for (std::size_t j = 1; j < len; ++j)
      if ((static_cast<unsigned char>(s[i + j]) & 0xC0) != 0x80) return i;
    i += len;
  }
  return std::string::npos;
}

Origin origin_of_offset(const std::string& file, const std::string& s, std::size_t off) {
  int line = 1, col = 1;
  for (std::size_t i = 0; i < off && i < s.size(); ++i) {
    if (s[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return Origin{file, line, col};
}

// 1-based line of the start of a second YAML document ("---" after content, or content
// after "..."), or 0.  Scanned by hand: yaml-cpp 0.7's LoadAll loops forever on some
// inputs (a lone ","), so only YAML::Load, which reads the first document, is used.
// Calls f(line, text) for each line of text (1-based, without "\n" or "\r") until f
// returns true; returns that line, or 0 when f never did.
template <class F>
int find_line(const std::string& text, F f) {
  int line = 0;
  std::size_t b = 0;
  while (b <= text.size()) {
    std::size_t e = text.find('\n', b);
    if (e == std::string::npos) e = text.size();
    std::string_view l(text.data() + b, e - b);
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    ++line;
    b = e + 1;
    if (f(l)) return line;
  }
  return 0;
}

int second_document_line(const std::string& text) {
  bool content = false, ended = false;
  return find_line(text, [&](std::string_view l) {
    auto marker = [&](std::string_view m) {
      return l.substr(0, 3) == m && (l.size() == 3 || l[3] == ' ' || l[3] == '\t');
    };
    if (marker("---")) {
      if (content || ended) return true;
      const auto rest = l.substr(3);
      const auto first = rest.find_first_not_of(" \t");
      if (first != std::string_view::npos && rest[first] != '#') content = true;
    } else if (marker("...")) {
      ended = true;
    } else {
      const auto first = l.find_first_not_of(" \t");
      const bool blank = first == std::string_view::npos || l[first] == '#';
      const bool directive = !content && !l.empty() && l[0] == '%';
      if (!blank && !directive) {
        if (ended) return true;
        content = true;
      }
    }
    return false;
  });
}

// 1-based line and text (trimmed) of the first line that is not blank, a comment, a
// directive or a bare document marker; {0, ""} if there is none.
std::pair<int, std::string> first_content(const std::string& text) {
  std::string found;
  const int line = find_line(text, [&](std::string_view l) {
    const auto first = l.find_first_not_of(" \t");
    if (first == std::string_view::npos || l[first] == '#' || l[0] == '%') return false;
    std::string_view t = l.substr(first);
    const auto hash = t.find(" #");
    if (hash != std::string_view::npos) t = t.substr(0, hash);
    while (!t.empty() && (t.back() == ' ' || t.back() == '\t')) t.remove_suffix(1);
    if (t == "---" || t == "...") return false;
    found = std::string(t);
    return true;
  });
  return {line, found};
}

// Parses text into one YAML document; false (with a diagnostic) on failure.
bool parse_document(Loader& L, const std::string& text, const Origin& file_origin, const std::string& key,
                    bool from_set, YAML::Node& out) {
  if (const int second = second_document_line(text)) {
    Origin o = file_origin;
    if (!from_set) {
      o.line = second;
      o.col = 1;
    }
    L.error(o, key, "more than one YAML document (--- or ...); " + L.doc + " is one document");
    return false;
  }
  try {
    out = YAML::Load(text);
    if (out.IsNull()) {
      // yaml-cpp 0.7 returns an empty document, without an error, for text it cannot start
      // on (a stray "," or "]" at the top); only a file without content, or an explicit
      // null, is really empty.
      const auto [line, content] = first_content(text);
      static const std::set<std::string> nulls = {"~", "null", "Null", "NULL", "--- ~", "--- null"};
      if (line > 0 && !nulls.count(content)) {
        Origin o = file_origin;
        if (!from_set) {
          o.line = line;
          o.col = 1;
        }
        L.error(o, key, "YAML syntax error: cannot read a document starting with \"" + content.substr(0, 20) + "\"");
        return false;
      }
    }
    return true;
  } catch (const YAML::ParserException& e) {
    Origin o = file_origin;
    if (!from_set && e.mark.line >= 0) {
      o.line = e.mark.line + 1;
      o.col = e.mark.column + 1;
    }
    L.error(o, key, "YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    L.error(file_origin, key, std::string("YAML error: ") + e.what());
  }
  return false;
}

std::string strip_index(const std::string& key) {
  // "output.views[2].width" -> "output.views[2]" -> "output.views"; "field.points[1]" -> "field.points".
  const auto dot = key.rfind('.');
  const auto br = key.rfind('[');
  if (br != std::string::npos && (dot == std::string::npos || br > dot)) return key.substr(0, br);
  if (dot != std::string::npos && br != std::string::npos && dot > br) return key.substr(0, dot);
  return "";
}

// Adds the problems that validation found to L, each at the origin of the key it names (or
// of the nearest enclosing key: output.views[0].width -> output.views[0] -> output.views);
// problems of a key whose value did not convert are left out, as that value kept its
// default and was reported already.
void place_diagnostics(Loader& L, std::vector<Diagnostic> found) {
  for (Diagnostic& d : found) {
    bool skip = false;
    for (std::string k = d.key; !k.empty(); k = strip_index(k))
      if (L.failed.count(k)) skip = true;
    if (skip) continue;
    Origin o{L.name, 0, 0};
    for (std::string k = d.key; !k.empty(); k = strip_index(k)) {
      if (auto it = L.origins.find(k); it != L.origins.end()) {
        o = it->second;
        break;
      }
    }
    d.file = o.file;
    d.line = o.line;
    d.col = o.col;
    L.diags.push_back(std::move(d));
  }
}

// Orders diagnostics for the reader: the file name's first, in line order (those without a
// line after them); then --set; then the rest, each group in the order found.
void sort_diagnostics(std::vector<Diagnostic>& diags, const std::string& name) {
  auto rank = [&](const Diagnostic& d) { return d.file == name ? 0 : d.file == "--set" ? 1 : 2; };
  std::stable_sort(diags.begin(), diags.end(), [&](const Diagnostic& a, const Diagnostic& b) {
    const int ra = rank(a), rb = rank(b);
    if (ra != rb) return ra < rb;
    if (ra != 0) return false;
    const int la = a.line > 0 ? a.line : std::numeric_limits<int>::max();
    const int lb = b.line > 0 ? b.line : std::numeric_limits<int>::max();
    return std::tie(la, a.col) < std::tie(lb, b.col);
  });
}

// ---------------------------------------------------------------------------------------
// The loader

// True, with a diagnostic at the first bad byte, when text cannot be a YAML text file.
bool binary_text(Loader& L, const std::string& text) {
  const auto bad = first_binary_byte(text);
  if (bad == std::string::npos) return false;
  char hex[8];
  std::snprintf(hex, sizeof hex, "0x%02x", static_cast<unsigned char>(text[bad]));
  L.error(origin_of_offset(L.name, text, bad), "",
          std::string("not a UTF-8 text file (byte ") + hex + "); " + L.doc + " is a YAML text file");
  return true;
}

// 1. Collect: the assignments of the scene file.
void collect_file(Loader& L, const std::string& text, std::vector<Assign>& assigns) {
  const Origin file_origin{L.name, 0, 0};
  if (binary_text(L, text)) return;
  YAML::Node root;
  if (!parse_document(L, text, file_origin, "", false, root)) return;
  if (root.IsMap()) {
    collect_root(L, root, file_origin, false, assigns);
  } else if (!root.IsNull() && root.IsDefined()) {
    L.error(
        L.at(root, Origin{L.name, 1, 1}, false), "",
        "the top level of a scene must be a map of sections (" + one_of(section_names()) + "), got " + kind_of(root));
  }
}

// A key given twice in the file in different forms (cell: {h:} and cell.h:).
void report_duplicate_forms(Loader& L, const std::vector<Assign>& assigns) {
  std::map<std::string, const Assign*> first;
  for (const auto& a : assigns) {
    auto [it, fresh] = first.emplace(a.key, &a);
    if (!fresh)
      L.error(a.key_at, a.key, "duplicate key (first given on line " + std::to_string(it->second->key_at.line) + ")");
  }
}

// 1a. A sweep variant: its values count as the file's; a swept key (any form of the field)
// must not also be given outside sweep:.
void add_swept_values(Loader& L, const std::vector<Assign>& sweep, std::vector<Assign>& assigns) {
  const std::size_t n_plain = assigns.size();
  std::vector<bool> dropped(n_plain, false);
  for (const Assign& sw : sweep) {
    const bool field = sw.key.rfind("field.", 0) == 0;
    for (std::size_t i = 0; i < n_plain; ++i)
      if (assigns[i].key == sw.key || (field && assigns[i].key.rfind("field.", 0) == 0)) {
        L.error(assigns[i].key_at, assigns[i].key,
                "also swept (sweep: " + sw.key +
                    (sw.key_at.line > 0 ? " on line " + std::to_string(sw.key_at.line) : std::string()) +
                    "); give it in one place");
        dropped[i] = true;  // the swept value is the one checked
      }
  }
  std::vector<Assign> kept;
  for (std::size_t i = 0; i < n_plain; ++i)
    if (!dropped[i]) kept.push_back(assigns[i]);
  kept.insert(kept.end(), sweep.begin(), sweep.end());
  assigns = std::move(kept);
}

// An override of one field of one view, output.views[index].field, applied once the views are read.
struct ViewOverride {
  std::size_t index;
  std::string field;
  Assign a;
};

// --set output.views[i].field=value; false (with a diagnostic) when the key is malformed or
// names no view key.
bool collect_view_override(Loader& L, const std::string& key, const YAML::Node& node, const Origin& so,
                           std::vector<ViewOverride>& view_overrides) {
  static const std::string vp = "output.views[";
  const auto close = key.find("].", vp.size());
  std::size_t idx = 0;
  const char* b = key.data() + vp.size();
  const char* e = key.data() + (close == std::string::npos ? key.size() : close);
  auto [ptr, ec] = std::from_chars(b, e, idx);
  if (close == std::string::npos || ec != std::errc() || ptr != e) {
    L.error(so, key, "expected output.views[<index>].<view key>, e.g. output.views[0].width=1280");
    return false;
  }
  const std::string field = key.substr(close + 2);
  if (!find_key(view_table(), field)) {
    std::vector<std::string> names;
    for (const auto& k : view_table()) names.push_back(k.name);
    L.error(so, key, unknown_word_message("view key", field, names, key.substr(0, close + 2)));
    return false;
  }
  view_overrides.push_back(ViewOverride{idx, field, Assign{key, node, so, so, true}});
  return true;
}

// 1b. Collect: the overrides, which replace what the file says.
void collect_overrides(Loader& L, const std::vector<std::string>& overrides, std::vector<Assign>& assigns,
                       std::vector<ViewOverride>& view_overrides) {
  for (const auto& o : overrides) {
    const Origin so{"--set", 0, 0};
    const auto eq = o.find('=');
    if (eq == std::string::npos) {
      L.error(so, o, "expected key=value, e.g. cell.h=2 mm");
      continue;
    }
    std::string key = o.substr(0, eq);
    while (!key.empty() && std::isspace(static_cast<unsigned char>(key.back()))) key.pop_back();
    while (!key.empty() && std::isspace(static_cast<unsigned char>(key.front()))) key.erase(key.begin());
    const std::string value = o.substr(eq + 1);
    if (first_binary_byte(value) != std::string::npos) {
      L.error(so, key, "the value is not UTF-8 text");
      continue;
    }
    YAML::Node node;
    if (!parse_document(L, value, so, key, true, node)) continue;
    const auto sections = section_names();
    if (std::find(sections.begin(), sections.end(), key) != sections.end()) {
      collect_section(L, key, node, so, true, assigns);  // --set 'cell={h: 2 mm, lx: 30 mm}'
      continue;
    }
    if (key.rfind("output.views[", 0) == 0) {
      collect_view_override(L, key, node, so, view_overrides);
      continue;
    }
    if (!is_known_dotted(key)) {
      L.error(so, key, unknown_key_message(key));
      continue;
    }
    assigns.push_back(Assign{key, node, so, so, true});
  }
}

// Final value of each key: the last assignment wins; an override of any form of the
// field replaces every form the file gave.  The first n_file assignments are the file's.
std::map<std::string, const Assign*> final_values(const std::vector<Assign>& assigns, std::size_t n_file) {
  std::map<std::string, const Assign*> final_of;
  bool field_overridden = false;
  for (std::size_t i = n_file; i < assigns.size(); ++i)
    if (assigns[i].key.rfind("field.", 0) == 0) field_overridden = true;
  for (std::size_t i = 0; i < assigns.size(); ++i) {
    const Assign& a = assigns[i];
    if (field_overridden && i < n_file && a.key.rfind("field.", 0) == 0) continue;
    if (i < n_file && final_of.count(a.key)) continue;  // file duplicate: already reported, keep the first
    final_of[a.key] = &a;
  }
  return final_of;
}

// The field: exactly one of points, b, ramp.
void apply_field(Loader& L, const std::map<std::string, const Assign*>& final_of, Params& p) {
  std::vector<const Assign*> forms;
  for (const char* f : {"field.points", "field.b", "field.ramp"})
    if (auto it = final_of.find(f); it != final_of.end()) forms.push_back(it->second);
  std::sort(forms.begin(), forms.end(), [&](const Assign* x, const Assign* y) {
    return std::tie(x->key_at.line, x->key_at.col) < std::tie(y->key_at.line, y->key_at.col);
  });
  if (forms.size() > 1) {
    for (std::size_t i = 1; i < forms.size(); ++i)
      L.error(forms[i]->key_at, forms[i]->key,
              "give exactly one of field.points, field.b, field.ramp (" + forms[0]->key + " is also given)");
    L.failed.insert("field.points");
  } else if (forms.size() == 1) {
    const Assign& a = *forms[0];
    if (a.key == "field.points") {
      apply_value(L, *find_key(params_table(), "field.points"), p, a.value, a.key, a.value_at, a.from_set, {});
    } else {
      bool ok = true;
      auto pts = a.key == "field.b" ? field_from_b(L, a, ok) : field_from_ramp(L, a, ok);
      L.origins["field.points"] = a.value_at;
      if (ok)
        p.field.points = pts;
      else
        L.failed.insert("field.points");
    }
  }
}

// 2. Apply: every final value to its field, the field's form, then the views' overrides.
Params apply_all(Loader& L, const std::map<std::string, const Assign*>& final_of,
                 const std::vector<ViewOverride>& view_overrides) {
  Params p;
  for (const auto& k : params_table()) {
    auto it = final_of.find(k.name);
    if (it == final_of.end() || k.name == "field.points") continue;
    const Assign& a = *it->second;
    const std::filesystem::path base = a.from_set ? std::filesystem::path() : L.base_dir;
    apply_value(L, k, p, a.value, a.key, a.value_at, a.from_set, base);
  }
  apply_field(L, final_of, p);
  for (const auto& vo : view_overrides) {
    if (L.failed.count("output.views")) break;
    if (vo.index >= p.output.views.size()) {
      L.error(vo.a.key_at, vo.a.key,
              "there are only " + std::to_string(p.output.views.size()) + " views (indices start at 0)");
      continue;
    }
    apply_value(L, *find_key(view_table(), vo.field), p.output.views[vo.index], vo.a.value, vo.a.key, vo.a.value_at,
                true, {});
  }
  return p;
}

// 2b. The idealized system (Sec. V) derives its cell from the lattice: L_x = n_x s,
//     L_y = n_y sqrt(3) s (s from Eq. 10), N from Eq. 11, periodic sides.  Keys the scene
//     sets anyway are kept, and validate() requires them to agree with the lattice.
void derive_idealized_cell(const std::map<std::string, const Assign*>& final_of, Params& p) {
  if (p.init.kind == InitParams::Kind::idealized && p.init.n_x >= 1 && p.init.n_y >= 1 && p.init.phi > 0 &&
      p.init.phi < 1 && p.bead.diameter > 0 && std::isfinite(p.bead.diameter)) {
    const IdealizedCell c = idealized_cell(p.init.n_x, p.init.n_y, p.init.phi, p.bead.diameter);
    if (!final_of.count("cell.lx")) p.cell.lx = c.lx;
    if (!final_of.count("cell.ly")) p.cell.ly = c.ly;
    if (!final_of.count("init.n")) p.init.n = c.n;
    if (!final_of.count("cell.periodic")) p.cell.periodic = true;
  }
}

// 2c. A file initial state sets N: the loader reads the file's bead count into init.n, so
//     that validation (capacity, area fraction) and the outputs see the beads the run will
//     have.  A scene may still state init.n, but it must be the file's count.
void count_file_beads(Loader& L, const std::map<std::string, const Assign*>& final_of, Params& p) {
  if (p.init.kind != InitParams::Kind::file || p.init.file.empty() || L.failed.count("init.file") ||
      L.failed.count("init.n"))
    return;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(p.init.file, ec)) return;
  const auto where = [&](const std::string& key) {
    auto it = L.origins.find(key);
    return it != L.origins.end() ? it->second : Origin{L.name, 0, 0};
  };
  try {
    const Snapshot from = read_xyz(p.init.file);
    const int file_beads = static_cast<int>(from.size());
    if (!final_of.count("init.n")) {
      p.init.n = file_beads;
    } else if (p.init.n != file_beads) {
      L.error(where("init.n"), "init.n",
              "is " + std::to_string(p.init.n) + " but init.file \"" + p.init.file + "\" holds " +
                  std::to_string(file_beads) + " beads; init.kind file takes N from the file: leave init.n out");
      L.failed.insert("init.n");
    }
  } catch (const std::exception& e) {
    L.error(where("init.file"), "init.file", e.what());
    L.failed.insert("init.file");
  }
}

// sweep: the swept values of one variant of a sweep (load_sweep()), or null for a plain
// scene, which must not have a sweep: section.
Params load(const std::string& text, const std::string& name, const std::vector<std::string>& overrides,
            const std::vector<Assign>* sweep = nullptr, const LoadOptions& opt = {}) {
  Loader L;
  L.name = name;
  L.sweep_mode = sweep != nullptr;
  L.base_dir = std::filesystem::path(name).parent_path();
  std::vector<Assign> assigns;
  collect_file(L, text, assigns);
  report_duplicate_forms(L, assigns);
  if (sweep) add_swept_values(L, *sweep, assigns);
  std::vector<ViewOverride> view_overrides;
  const std::size_t n_file = assigns.size();
  collect_overrides(L, overrides, assigns, view_overrides);
  const auto final_of = final_values(assigns, n_file);
  Params p = apply_all(L, final_of, view_overrides);
  derive_idealized_cell(final_of, p);
  count_file_beads(L, final_of, p);
  // 3. Validate, placing each problem at the key it names.
  place_diagnostics(L, validate(p, opt));
  if (!L.diags.empty()) {
    sort_diagnostics(L.diags, name);
    throw SceneError(std::move(L.diags));
  }
  return p;
}

// ---------------------------------------------------------------------------------------
// Writing

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20 || c == 0x7f) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\x%02x", c);
          out += buf;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out + "\"";
}

std::string reals_yaml(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + exact(v[i]);
  return s + "]";
}

template <class S>
std::string value_yaml(const Key<S>& k, const S& cs, const std::string& indent);
std::string films_yaml(const std::vector<FilmSpec>& films, const std::string& indent);

std::string views_yaml(const std::vector<ViewSpec>& views, const std::string& indent) {
  if (views.empty()) return "[]";
  std::string s;
  for (const auto& v : views) {
    bool first = true;
    for (const auto& k : view_table()) {
      s += "\n" + indent + (first ? "- " : "  ") + k.name + ": " + value_yaml(k, v, indent + "    ");
      first = false;
    }
  }
  return s;
}

// Every key of table as "key: value" lines at indent, the first after `first` ("- " for a
// list entry).
template <class S>
std::string map_yaml(const std::vector<Key<S>>& table, const S& obj, const std::string& indent,
                     const std::string& first) {
  std::string s;
  bool at_first = true;
  for (const auto& k : table) {
    s += "\n" + indent + (at_first ? first : std::string(first.size(), ' ')) + k.name + ": " +
         value_yaml(k, obj, indent + std::string(first.size(), ' ') + "  ");
    at_first = false;
  }
  return s;
}

std::string films_yaml(const std::vector<FilmSpec>& films, const std::string& indent) {
  if (films.empty()) return "[]";
  std::string s;
  for (const auto& f : films) {
    s += map_yaml(film_table(), f, indent, "- ");
    s += "\n" + indent + "  panels:";
    const std::string pi = indent + "    ";
    for (const auto& fp : f.panels) {
      s += map_yaml(film_panel_table(), fp, pi, "- ");
      if (fp.kind == FilmPanel::Kind::view)
        s += "\n" + pi + "  view:" + map_yaml(view_table(), fp.view, pi + "    ", "");
      else
        s += "\n" + pi + "  chart:" + map_yaml(chart_table(), fp.chart, pi + "    ", "");
    }
  }
  return s;
}

template <class S>
std::string value_yaml(const Key<S>& k, const S& cs, const std::string& indent) {
  S& s = const_cast<S&>(cs);  // accessors hand out mutable references; we only read
  return std::visit(
      [&](auto&& ref) -> std::string {
        using R = std::decay_t<decltype(ref)>;
        if constexpr (std::is_same_v<R, Acc<S, double>>) {
          return exact(ref(s));
        } else if constexpr (std::is_same_v<R, Acc<S, bool>>) {
          return ref(s) ? "true" : "false";
        } else if constexpr (std::is_same_v<R, Acc<S, int>>) {
          return std::to_string(ref(s));
        } else if constexpr (std::is_same_v<R, Acc<S, std::uint64_t>>) {
          return std::to_string(ref(s));
        } else if constexpr (std::is_same_v<R, Acc<S, std::string>>) {
          return quote(ref(s));
        } else if constexpr (std::is_same_v<R, Acc<S, std::vector<double>>>) {
          return reals_yaml(ref(s));
        } else if constexpr (std::is_same_v<R, Choice<S>>) {
          const int i = ref.get(s);
          return i >= 0 && i < static_cast<int>(ref.names.size()) ? ref.names[i] : "\"?\"";
        } else if constexpr (std::is_same_v<R, Acc<S, std::vector<FieldPoint>>>) {
          std::string out = "[";
          const auto& pts = ref(s);
          for (std::size_t i = 0; i < pts.size(); ++i)
            out += (i ? ", [" : "[") + exact(pts[i].t) + ", " + exact(pts[i].b) + "]";
          return out + "]";
        } else if constexpr (std::is_same_v<R, Acc<S, std::vector<ViewSpec>>>) {
          return views_yaml(ref(s), indent);
        } else {
          return films_yaml(ref(s), indent);
        }
      },
      k.ref);
}

// ---------------------------------------------------------------------------------------
// Comparing

template <class S>
bool same_by_table(const std::vector<Key<S>>& table, const S& ca, const S& cb) {
  S& a = const_cast<S&>(ca);
  S& b = const_cast<S&>(cb);
  for (const auto& k : table) {
    const bool eq = std::visit(
        [&](auto&& ref) -> bool {
          using R = std::decay_t<decltype(ref)>;
          if constexpr (std::is_same_v<R, Choice<S>>) {
            return ref.get(a) == ref.get(b);
          } else if constexpr (std::is_same_v<R, Acc<S, std::vector<FieldPoint>>>) {
            const auto &x = ref(a), &y = ref(b);
            if (x.size() != y.size()) return false;
            for (std::size_t i = 0; i < x.size(); ++i)
              if (x[i].t != y[i].t || x[i].b != y[i].b) return false;
            return true;
          } else if constexpr (std::is_same_v<R, Acc<S, std::vector<ViewSpec>>>) {
            const auto &x = ref(a), &y = ref(b);
            if (x.size() != y.size()) return false;
            for (std::size_t i = 0; i < x.size(); ++i)
              if (!same_by_table(view_table(), x[i], y[i]) || x[i].side_axis != y[i].side_axis) return false;
            return true;
          } else if constexpr (std::is_same_v<R, Acc<S, std::vector<FilmSpec>>>) {
            const auto &x = ref(a), &y = ref(b);
            if (x.size() != y.size()) return false;
            for (std::size_t i = 0; i < x.size(); ++i) {
              if (!same_by_table(film_table(), x[i], y[i]) || x[i].panels.size() != y[i].panels.size()) return false;
              for (std::size_t j = 0; j < x[i].panels.size(); ++j) {
                const FilmPanel &u = x[i].panels[j], &w = y[i].panels[j];
                if (u.kind != w.kind || !same_by_table(film_panel_table(), u, w)) return false;
                if (u.kind == FilmPanel::Kind::view &&
                    (!same_by_table(view_table(), u.view, w.view) || u.view.side_axis != w.view.side_axis))
                  return false;
                if (u.kind == FilmPanel::Kind::chart && !same_by_table(chart_table(), u.chart, w.chart)) return false;
              }
            }
            return true;
          } else {
            return ref(a) == ref(b);
          }
        },
        k.ref);
    if (!eq) return false;
  }
  return true;
}

// ---------------------------------------------------------------------------------------
// Validation

// The colour names render::parse_color() knows.
const std::vector<std::string>& known_color_names() {
  static const std::vector<std::string> n = {"white", "black", "gray",   "grey",   "red",
                                             "green", "blue",  "yellow", "orange", "transparent"};
  return n;
}

// As render::parse_color() reads colours: case and blanks ignored, a name or #rgb/#rrggbb/#rrggbbaa.
bool is_color(const std::string& text) {
  std::string s;
  for (char c : text)
    if (!std::isspace(static_cast<unsigned char>(c)))
      s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const auto& names = known_color_names();
  if (std::find(names.begin(), names.end(), s) != names.end()) return true;
  return !s.empty() && s[0] == '#' && (s.size() == 4 || s.size() == 7 || s.size() == 9) &&
         std::all_of(s.begin() + 1, s.end(), [](char c) { return std::isxdigit(static_cast<unsigned char>(c)) != 0; });
}

// The range and value rules of every key of table; file_stems: also that Flag::filename
// values can name a file (views name their movies, panels' views name nothing).
template <class S>
void check_table(const std::vector<Key<S>>& table, const S& cs, const std::string& prefix, std::vector<Diagnostic>& out,
                 bool file_stems = true) {
  S& s = const_cast<S&>(cs);
  auto add = [&](const Key<S>& k, const std::string& msg) {
    out.push_back(Diagnostic{"", 0, 0, prefix + k.name, msg});
  };
  for (const auto& k : table) {
    std::visit(
        [&](auto&& ref) {
          using R = std::decay_t<decltype(ref)>;
          if constexpr (std::is_same_v<R, Acc<S, double>>) {
            const double v = ref(s);
            if (!std::isfinite(v))
              add(k, "is not finite (" + num(v) + ")");
            else if (!k.range.contains(v))
              add(k, k.range.describe(k.dim) + ", got " + show(v, k.dim, 4));
          } else if constexpr (std::is_same_v<R, Acc<S, int>>) {
            const int v = ref(s);
            if (!k.range.contains(v)) add(k, k.range.describe(Dim::none) + ", got " + std::to_string(v));
          } else if constexpr (std::is_same_v<R, Acc<S, std::vector<double>>>) {
            const auto& v = ref(s);
            for (double x : v)
              if (!std::isfinite(x)) add(k, "has a value that is not finite (" + num(x) + ")");
            if (!k.lens.empty() && std::find(k.lens.begin(), k.lens.end(), v.size()) == k.lens.end()) {
              std::string want;
              for (std::size_t j = 0; j < k.lens.size(); ++j) want += (j ? " or " : "") + std::to_string(k.lens[j]);
              add(k, "expected a list of " + want + " values, got " + std::to_string(v.size()));
            }
          } else if constexpr (std::is_same_v<R, Choice<S>>) {
            const int i = ref.get(s);
            if (i < 0 || i >= static_cast<int>(ref.names.size())) add(k, "is not one of " + one_of(ref.names));
          } else if constexpr (std::is_same_v<R, Acc<S, std::string>>) {
            const std::string& v = ref(s);
            if (k.flag == Flag::color) {
              if (!is_color(v))
                add(k, "expected a colour #rgb, #rrggbb, #rrggbbaa or one of " + one_of(known_color_names()) +
                           ", got \"" + v + "\"");
            } else if (k.flag == Flag::colormap) {
              const auto& maps = colormap_names();  // sim/model/params.hpp, the list the renderer draws
              if (std::find(maps.begin(), maps.end(), v) == maps.end()) {
                std::string msg = "unknown colour map \"" + v + "\", expected one of " + one_of(maps);
                if (auto best = closest(v, maps)) msg += "; did you mean `" + *best + "`?";
                add(k, msg);
              }
            } else if (k.flag == Flag::filename && file_stems) {
              const bool good = !v.empty() && v[0] != '.' && std::all_of(v.begin(), v.end(), [](char c) {
                return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
              });
              if (!good)
                add(k, "\"" + v + "\" is not a usable file stem (letters, digits, _ - . only, not starting with .)");
            }
          }
        },
        k.ref);
  }
}

// The rules of one view with its keys' prefix ("output.views[0]."): each key's range, and
// the windows well ordered; films: also the rules a scene's filmed views add (even sizes
// for H.264, something written, names usable as file stems, an increasing color_range).
void check_view(const ViewSpec& v, const std::string& pre, bool films, std::vector<Diagnostic>& out) {
  auto add = [&](const std::string& key, const std::string& msg) { out.push_back(Diagnostic{"", 0, 0, key, msg}); };
  check_table(view_table(), v, pre, out, films);
  if (films && v.mp4) {
    if (v.width > 0 && v.width % 2)
      add(pre + "width", std::to_string(v.width) + " is odd; H.264 (mp4) needs an even width");
    if (v.height > 0 && v.height % 2)
      add(pre + "height", std::to_string(v.height) + " is odd; H.264 (mp4) needs an even height");
  }
  if (films && !v.png && !v.mp4) add(pre + "mp4", "the view writes nothing: set png or mp4 to true");
  if (v.crop.size() == 4 && !(v.crop[0] < v.crop[2] && v.crop[1] < v.crop[3]))
    add(pre + "crop", "expected [x0, y0, x1, y1] with x0 < x1 and y0 < y1");
  if (v.slab.size() == 2 && !(v.slab[0] < v.slab[1])) add(pre + "slab", "expected [lo, hi] with lo < hi");
  if (films && v.color_range.size() == 2 && !(v.color_range[0] < v.color_range[1]))
    add(pre + "color_range", "expected [lo, hi] with lo < hi");
  if (v.color_by == ViewSpec::ColorBy::field && v.field.empty())
    add(pre + "field", "color_by is field but no field is named");
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Public API

std::vector<std::string> scene_keys() {
  std::vector<std::string> out;
  for (const auto& k : params_table()) {
    if (k.name == "field.points") {
      out.push_back("field.points");
      out.push_back("field.b");
      for (const auto& r : kRampKeys) out.push_back("field.ramp." + r);
      continue;
    }
    out.push_back(k.name);
    if (k.name == "output.views")
      for (const auto& v : view_table()) out.push_back("output.views[]." + v.name);
    if (k.name == "output.films") {
      for (const auto& f : film_table()) out.push_back("output.films[]." + f.name);
      for (const auto& f : film_panel_table()) out.push_back("output.films[].panels[]." + f.name);
      for (const auto& v : view_table()) out.push_back("output.films[].panels[].view." + v.name);
      for (const auto& c : chart_table()) out.push_back("output.films[].panels[].chart." + c.name);
    }
  }
  return out;
}

bool same_params(const Params& a, const Params& b) { return same_by_table(params_table(), a, b); }

std::string resolved_yaml(const Params& p) {
  std::string out = "# magbeads resolved scene: every key, SI units\n";
  std::string section;
  for (const auto& k : params_table()) {
    const auto dot = k.name.find('.');
    const std::string sec = k.name.substr(0, dot);
    if (sec != section) {
      out += sec + ":\n";
      section = sec;
    }
    out += "  " + k.name.substr(dot + 1) + ": " + value_yaml(k, p, "    ") + "\n";
  }
  return out;
}

namespace {
// A resolved scene as (dotted key, value text) in file order: a section line "sec:", then one
// "  key: value" line per key, continued by deeper-indented lines (views).
std::vector<std::pair<std::string, std::string>> resolved_entries(const std::string& text) {
  std::vector<std::pair<std::string, std::string>> out;
  std::istringstream in(text);
  std::string line, section;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line[0] != ' ') {
      section = line.substr(0, line.find(':'));
    } else if (line.rfind("    ", 0) == 0 && !out.empty()) {
      out.back().second += "\n" + line;
    } else {
      const std::size_t b = line.find_first_not_of(' '), c = line.find(':', b);
      if (b == std::string::npos || c == std::string::npos) continue;
      const std::size_t v = line.find_first_not_of(' ', c + 1);
      out.emplace_back(section + "." + line.substr(b, c - b), v == std::string::npos ? "" : line.substr(v));
    }
  }
  return out;
}
}  // namespace

std::vector<ResolvedDifference> resolved_differences(const std::string& a, const std::string& b,
                                                     const std::vector<std::string>& ignore) {
  const auto ea = resolved_entries(a), eb = resolved_entries(b);
  auto value_in = [](const std::vector<std::pair<std::string, std::string>>& e, const std::string& key) {
    for (const auto& [k, v] : e)
      if (k == key) return std::optional<std::string>(v);
    return std::optional<std::string>();
  };
  auto shown = [](const std::optional<std::string>& v) {
    if (!v) return std::string("absent");
    std::string s = *v;
    for (char& ch : s)
      if (ch == '\n') ch = ' ';
    return s.size() > 60 ? s.substr(0, 57) + "..." : s;
  };
  std::vector<ResolvedDifference> out;
  std::set<std::string> seen;
  for (const auto* e : {&ea, &eb})
    for (const auto& entry : *e) {
      const std::string& key = entry.first;
      if (!seen.insert(key).second || std::find(ignore.begin(), ignore.end(), key) != ignore.end()) continue;
      const auto va = value_in(ea, key), vb = value_in(eb, key);
      if (va != vb) out.push_back(ResolvedDifference{key, shown(va), shown(vb)});
    }
  return out;
}

namespace {

// Collects validate()'s problems, each with its key; the loader places them in the file.
struct Report {
  std::vector<Diagnostic>& out;
  void operator()(const std::string& key, const std::string& msg) const {
    out.push_back(Diagnostic{"", 0, 0, key, msg});
  }
};

// The cell: the gap holds a bead, the beads fit, periodic sides hold the list ranges.
void check_cell(const Params& p, const Report& add) {
  const double a = p.bead.diameter;
  const double gap = p.cell.h - p.cell.sandpaper_thickness;
  const bool a_ok = std::isfinite(a) && a > 0;
  const bool gap_ok = a_ok && std::isfinite(gap) && gap > a;

  // Geometry: the gap above the sandpaper must hold a bead.
  if (a_ok && std::isfinite(gap) && !(gap > a))
    add("cell.h", "the gap h - xi = " + show(p.cell.h, Dim::length) + " - " +
                      show(p.cell.sandpaper_thickness, Dim::length) + " = " + show(gap, Dim::length) +
                      " must exceed the bead diameter a = " + show(a, Dim::length));

  // Capacity: 90% of hexagonal close packing per layer, close-packed layers in the gap.
  if (gap_ok && p.cell.lx > 0 && p.cell.ly > 0 && std::isfinite(p.cell.lx * p.cell.ly) && p.init.n >= 1) {
    const double per_layer = std::floor(0.9 * p.cell.lx * p.cell.ly / (a * a * std::sqrt(3.0) / 2.0));
    const double layers = 1.0 + std::floor((gap - a) / (a * std::sqrt(2.0 / 3.0)));
    const double cap = per_layer * layers;
    if (static_cast<double>(p.init.n) > cap)
      add("init.n", std::to_string(p.init.n) + " beads do not fit: at most " + num(cap, 12) + " (" +
                        num(per_layer, 12) + " per layer, 90% of hexagonal close packing of " +
                        show(p.cell.lx, Dim::length) + " x " + show(p.cell.ly, Dim::length) + ", times " +
                        num(layers, 6) + " layer(s) in the gap h - xi = " + show(gap, Dim::length) + ")");
  }

  // Periodic sides: the minimum image is unique only while every list range fits in
  // half the box (the dipole cutoff plus the dipole list's skin, Sec. V's idealized system).
  if (p.cell.periodic && std::isfinite(p.magnetic.cutoff) && std::isfinite(p.neighbour.skin) &&
      std::isfinite(p.neighbour.far_skin)) {
    // (derive() shortens neighbour.far_skin to fit, down to neighbour.skin)
    const double reach = std::max(p.magnetic.cutoff, a) + derive(p).far_skin;
    const double half = 0.5 * std::min(p.cell.lx, p.cell.ly);
    if (p.field.max_abs() > 0 && !(reach < half))
      add("cell.periodic", "with periodic sides r_c + skin = " + show(reach, Dim::length) +
                               " must be below half the smaller side, " + show(half, Dim::length) +
                               "; use a smaller magnetic.cutoff or a larger cell");
  }
}

// The field schedule: at least one point, finite, times increasing.
void check_field(const Params& p, const Report& add) {
  const auto& pts = p.field.points;
  if (pts.empty()) add("field.points", "needs at least one [t, B] point");
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const std::string key = "field.points[" + std::to_string(i) + "]";
    if (!std::isfinite(pts[i].t) || !std::isfinite(pts[i].b)) {
      add(key, "is not finite");
    } else if (i > 0 && !(pts[i].t > pts[i - 1].t)) {
      add(key, "times must increase strictly: point " + std::to_string(i) + " (t = " + show(pts[i].t, Dim::time) +
                   ") does not come after point " + std::to_string(i - 1) + " (t = " + show(pts[i - 1].t, Dim::time) +
                   ")");
    }
  }
}

// The dipole interaction: the tail, the near/far split and its impulses.
void check_magnetic(const Params& p, const Report& add) {
  const double a = p.bead.diameter;
  // The mean-field tail (sim/physics/tail.hpp) treats the beads beyond r_c as a uniform layer: that
  // needs r_c of a bead diameter at least (at r_c -> 0 its integrals diverge).
  if (p.magnetic.tail == MagneticParams::Tail::mean_field && p.field.max_abs() > 0 && !(p.magnetic.cutoff >= a))
    add("magnetic.cutoff", show(p.magnetic.cutoff, Dim::length) + " is below one bead diameter (" +
                               show(a, Dim::length) + "), where magnetic.tail: mean_field (the default) is no " +
                               "approximation; use a cutoff of at least " + show(a, Dim::length) +
                               ", or magnetic.tail: none");

  // Multiple time stepping: the switching region [r_s - w, r_s] lies within (0, r_c].
  if (p.magnetic.far_every != 1 && std::isfinite(p.magnetic.near_cutoff) && std::isfinite(p.magnetic.switch_width)) {
    const double rs = p.magnetic.near_cutoff, w = p.magnetic.switch_width;
    if (!(rs - w >= 0.0))
      add("magnetic.switch_width", show(w, Dim::length) + " exceeds magnetic.near_cutoff = " + show(rs, Dim::length) +
                                       "; the switch runs from r_s - w to r_s and needs r_s - w >= 0");
    if (std::isfinite(p.magnetic.cutoff) && !(rs <= p.magnetic.cutoff))
      add("magnetic.near_cutoff", show(rs, Dim::length) +
                                      " is beyond magnetic.cutoff = " + show(p.magnetic.cutoff, Dim::length) +
                                      "; the near part must lie within the cutoff");
  }

  // The near part's impulse (magnetic.near_every = m > 1) needs the split, and its blocks must
  // tile the far part's: m divides far_every.
  if (p.magnetic.near_every > 1) {
    const Derived dd = derive(p);
    if (dd.magnetic_on && dd.far_every == 1)
      add("magnetic.near_every", std::to_string(p.magnetic.near_every) +
                                     " needs the near/far split, which magnetic.far_every = 1 turns off; use"
                                     " magnetic.near_every: 1, or magnetic.far_every > 1");
    else if (dd.magnetic_on && dd.far_every % p.magnetic.near_every != 0)
      add("magnetic.near_every", std::to_string(p.magnetic.near_every) + " does not divide magnetic.far_every = " +
                                     std::to_string(dd.far_every) + "; near blocks must tile the far block (try " +
                                     std::to_string(std::gcd(dd.far_every, p.magnetic.near_every)) + ")");
  }
}

// Time step and overlap: the stability margins (sim/physics/stability.hpp), unless
// --allow-unstable, and a step within the run.
void check_time_step(const Params& p, const LoadOptions& opt, const Report& add) {
  if (!opt.allow_unstable)
    for (Diagnostic& d : stability_diagnostics(p)) add.out.push_back(std::move(d));
  if (std::isfinite(p.run.dt) && p.run.dt > 0 && std::isfinite(p.run.duration) && p.run.duration > 0 &&
      p.run.dt > p.run.duration)
    add("run.dt", "is longer than run.duration = " + show(p.run.duration, Dim::time));
}

// The initial state: a file that exists, or the idealized system's own cell.
void check_initial_state(const Params& p, const Report& add) {
  const double a = p.bead.diameter;
  const bool a_ok = std::isfinite(a) && a > 0;
  if (p.init.kind == InitParams::Kind::file) {
    if (p.init.file.empty()) {
      add("init.kind", "is file but init.file is not given");
    } else {
      std::error_code ec;
      const auto st = std::filesystem::status(p.init.file, ec);
      if (ec || !std::filesystem::exists(st))
        add("init.file", "no such file \"" + p.init.file + "\"");
      else if (std::filesystem::is_directory(st))
        add("init.file", "\"" + p.init.file + "\" is a directory, expected an extended-XYZ file");
    }
  }

  // The idealized system (Sec. V): the cell must be the lattice's (the loader derives it
  // when the scene leaves it out), periodic, and tall enough for upright triangles.
  if (p.init.kind == InitParams::Kind::idealized && p.init.n_x >= 1 && p.init.n_y >= 1 && p.init.phi > 0 &&
      p.init.phi < 1 && a_ok) {
    const IdealizedCell c = idealized_cell(p.init.n_x, p.init.n_y, p.init.phi, a);
    auto agrees = [](double x, double y) { return std::fabs(x - y) <= 1e-9 * std::fabs(y); };
    const std::string lattice = " (n_x = " + std::to_string(p.init.n_x) + ", n_y = " + std::to_string(p.init.n_y) +
                                ", phi = " + num(p.init.phi, 4) + ", s = " + show(c.s, Dim::length, 4) + ")";
    if (!agrees(p.cell.lx, c.lx))
      add("cell.lx", "init.kind idealized needs L_x = n_x s = " + show(c.lx, Dim::length, 6) + lattice + ", got " +
                         show(p.cell.lx, Dim::length, 6) + "; leave cell.lx out and it is derived");
    if (!agrees(p.cell.ly, c.ly))
      add("cell.ly", "init.kind idealized needs L_y = n_y sqrt(3) s = " + show(c.ly, Dim::length, 6) + lattice +
                         ", got " + show(p.cell.ly, Dim::length, 6) + "; leave cell.ly out and it is derived");
    if (p.init.n != c.n)
      add("init.n", "init.kind idealized needs N = " + std::to_string(c.n) + " (Eq. 11)" + lattice + ", got " +
                        std::to_string(p.init.n) + "; leave init.n out and it is derived");
    if (!p.cell.periodic)
      add("cell.periodic", "init.kind idealized needs periodic sides (Sec. V); leave cell.periodic out");
    const double need = p.cell.sandpaper_thickness + (1.0 + std::sqrt(3.0) / 2.0) * a;
    if (std::isfinite(p.cell.h) && p.cell.h < need)
      add("cell.h", "init.kind idealized needs h >= xi + (1 + sqrt(3)/2) a = " + show(need, Dim::length, 4) +
                        " for upright triangles, got " + show(p.cell.h, Dim::length, 4));
  }
}

// The analysis: bins that are not too many or too wide, intervals no shorter than a step.
void check_analysis(const Params& p, const Report& add) {
  if (p.analysis.velocity_pdf && p.analysis.velocity_bin > 0 && p.analysis.velocity_max > 0 &&
      p.analysis.velocity_max / p.analysis.velocity_bin > 1e6)
    add("analysis.velocity_bin", "gives more than 10^6 bins over [-velocity_max, velocity_max]; use a wider bin");
  if (p.analysis.g_rho && p.analysis.g_rho_bin > 0 && p.analysis.g_rho_max > 0 &&
      !(p.analysis.g_rho_bin < p.analysis.g_rho_max))
    add("analysis.g_rho_bin", "must be smaller than analysis.g_rho_max = " + show(p.analysis.g_rho_max, Dim::length));
  if (std::isfinite(p.analysis.interval) && std::isfinite(p.run.dt) && p.run.dt > 0 &&
      (p.analysis.structure || p.analysis.g_rho || p.analysis.theta) && p.analysis.interval < p.run.dt)
    add("analysis.interval", "is shorter than run.dt = " + show(p.run.dt, Dim::time));
  if (std::isfinite(p.analysis.velocity_interval) && std::isfinite(p.run.dt) && p.run.dt > 0 &&
      p.analysis.velocity_pdf && p.analysis.velocity_interval < p.run.dt)
    add("analysis.velocity_interval", "is shorter than run.dt = " + show(p.run.dt, Dim::time));
}

// The filmed views: each by check_view(), and names that differ.
void check_views(const Params& p, const Report& add) {
  std::map<std::string, std::size_t> names;
  for (std::size_t i = 0; i < p.output.views.size(); ++i) {
    const ViewSpec& v = p.output.views[i];
    const std::string pre = "output.views[" + std::to_string(i) + "].";
    check_view(v, pre, true, add.out);
    if (!v.name.empty()) {
      auto [it, fresh] = names.emplace(v.name, i);
      if (!fresh)
        add(pre + "name", "\"" + v.name + "\" is also the name of output.views[" + std::to_string(it->second) +
                              "]; views write <name>.mp4, so names must differ");
    }
  }
}

// One chart of a film: its keys, a column the run writes, and a fixed value range.
void check_chart(const Params& p, const ChartSpec& c, const std::string& pre, const Report& add) {
  check_table(chart_table(), c, pre, add.out);
  const Column* col = find_column(c.column);
  if (!col) {
    std::vector<std::string> names;
    for (const Column& k : chart_columns()) names.push_back(k.name);
    std::string msg = "unknown column \"" + c.column + "\" (a column of observables.csv or structure.csv)";
    if (auto best = closest(c.column, names)) msg += "; did you mean `" + *best + "`?";
    add(pre + "column", msg);
    return;
  }
  if (c.column == "t_s") add(pre + "column", "t_s is the time axis of every chart; choose a quantity to plot");
  if (col->file == ColumnFile::structure && !p.analysis.structure)
    add(pre + "column", c.column + " is a column of structure.csv: set analysis.structure: true");
  if (c.range.size() == 2 && !(c.range[0] < c.range[1])) add(pre + "range", "expected [lo, hi] with lo < hi");
  if (c.range.empty() && !chart_known_range(p, c.column))
    add(pre + "range",
        "the range of " + c.column + " is not known before the run, and a chart's axes stay fixed: give [lo, hi]");
}

// The films: their keys, even frame sizes for H.264, their panels (views by check_view(),
// charts by check_chart(), spans that fit the grid), and names apart from each other and from
// the views' (each writes <name>.mp4).
void check_films(const Params& p, const Report& add) {
  std::map<std::string, std::string> names;
  for (std::size_t i = 0; i < p.output.views.size(); ++i)
    names.emplace(p.output.views[i].name, "output.views[" + std::to_string(i) + "]");
  for (std::size_t i = 0; i < p.output.films.size(); ++i) {
    const FilmSpec& f = p.output.films[i];
    const std::string pre = "output.films[" + std::to_string(i) + "].";
    check_table(film_table(), f, pre, add.out);
    if (f.mp4)
      for (const auto& [key, v] : {std::pair{"width", f.width}, std::pair{"height", f.height}})
        if (v % 2) add(pre + key, std::to_string(v) + " is odd; H.264 (mp4) needs an even " + key);
    if (!f.png && !f.mp4) add(pre + "mp4", "the film writes nothing: set png or mp4 to true");
    if (!f.name.empty()) {
      auto [it, fresh] = names.emplace(f.name, pre.substr(0, pre.size() - 1));
      if (!fresh)
        add(pre + "name", "\"" + f.name + "\" is also the name of " + it->second +
                              "; films and views write <name>.mp4, so names must differ");
    }
    for (std::size_t j = 0; j < f.panels.size(); ++j) {
      const FilmPanel& fp = f.panels[j];
      const std::string pp = pre + "panels[" + std::to_string(j) + "].";
      check_table(film_panel_table(), fp, pp, add.out);
      if (fp.column_span > f.columns)
        add(pp + "column_span",
            std::to_string(fp.column_span) + " is more than the film's " + std::to_string(f.columns) + " columns");
      if (fp.kind == FilmPanel::Kind::view)
        check_view(fp.view, pp + "view.", false, add.out);
      else
        check_chart(p, fp.chart, pp + "chart.", add);
    }
  }
}

}  // namespace

std::vector<Diagnostic> validate(const Params& p, const LoadOptions& opt) {
  std::vector<Diagnostic> out;
  const Report add{out};
  check_table(params_table(), p, "", out);
  check_cell(p, add);
  check_field(p, add);
  check_magnetic(p, add);
  check_time_step(p, opt, add);
  check_initial_state(p, add);
  check_analysis(p, add);
  check_views(p, add);
  check_films(p, add);
  return out;
}

Params load_scene_text(const std::string& text, const std::string& name, const std::vector<std::string>& overrides,
                       const LoadOptions& opt) {
  return load(text, name, overrides, nullptr, opt);
}

namespace {
// The bytes of an input file; what names it in messages ("scene file", "panel spec").
std::string read_scene_file(const std::string& path, const std::string& what = "scene file") {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw SceneError({Diagnostic{path, 0, 0, "", "is a directory, expected a " + what}});
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError({Diagnostic{path, 0, 0, "", "cannot open the " + what + ": " + std::strerror(errno)}});
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw SceneError({Diagnostic{path, 0, 0, "", "cannot read the " + what}});
  return ss.str();
}
}  // namespace

Params load_scene(const std::string& path, const std::vector<std::string>& overrides, const LoadOptions& opt) {
  const std::string text = read_scene_file(path);
  // A zero-byte or blank file is a failed copy far more often than a wish for every default
  // (the paper's whole 20 s main case).
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw SceneError({Diagnostic{path, 0, 0, "", "the scene file is empty; write {} to run every default"}});
  return load(text, path, overrides, nullptr, opt);
}

// ---------------------------------------------------------------------------------------
// Sweeps
//
// A sweep scene is a scene with a top-level `sweep:` map of dotted keys to lists of
// values.  load_sweep() reads that map, forms the Cartesian product (first key slowest)
// and loads each variant through load() with its values as if the file gave them at the
// list element's line and column, so every value is checked by the same rules as a plain
// scene.  Every problem of every variant is collected before anything is thrown.

namespace {

// A swept value as text: the scalar as written ("1.2 mm"), a collection in YAML flow form.
std::string value_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  if (n.IsNull()) return "null";
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

// The part of a folder name for one value: letters, digits and . + - kept, blanks dropped,
// everything else (/ , [ ] { } : = and so on) becomes '-'.
std::string safe_name(const std::string& text) {
  std::string s;
  for (const char c : text) {
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '+' || c == '-')
      s += c;
    else if (!std::isspace(static_cast<unsigned char>(c)))
      s += '-';
  }
  if (s.empty() || s == "." || s == "..") s = "empty";
  return s;
}

// The SI value of key in p when the key holds one number, else NaN.
double si_value(const std::string& key, const Params& p, const YAML::Node& v) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  if (key == "field.b") {
    try {
      return read_real(v, Dim::field);
    } catch (const ValueError&) {
      return nan;
    }
  }
  const Key<Params>* k = find_key(params_table(), key);
  if (!k) return nan;
  Params q = p;
  return std::visit(
      [&](auto&& ref) -> double {
        using R = std::decay_t<decltype(ref)>;
        if constexpr (std::is_same_v<R, Acc<Params, double>> || std::is_same_v<R, Acc<Params, int>> ||
                      std::is_same_v<R, Acc<Params, std::uint64_t>> || std::is_same_v<R, Acc<Params, bool>>)
          return static_cast<double>(ref(q));
        else
          return nan;
      },
      k->ref);
}

}  // namespace

bool is_sweep_scene(const std::string& path) {
  try {
    const std::string text = read_scene_file(path);
    if (first_binary_byte(text) != std::string::npos || second_document_line(text)) return false;
    const YAML::Node root = YAML::Load(text);
    if (!root.IsMap()) return false;
    for (auto it = root.begin(); it != root.end(); ++it)
      if (it->first.IsScalar() && it->first.Scalar() == "sweep") return true;
  } catch (...) {}
  return false;
}

namespace {

// One swept key and its values, each an assignment at the value's own line and column.
struct Axis {
  std::string key;
  std::vector<Assign> values;
};

// Adds (or replaces) the axis of one swept key; a section, an unknown key or a value that is
// not a non-empty list is reported instead.
void add_axis(Loader& L, std::vector<Axis>& axes, const std::string& key, const YAML::Node& v, const Origin& ko,
              const Origin& vo, bool from_set) {
  const std::string where = "sweep." + key;
  const auto sections = section_names();
  if (std::find(sections.begin(), sections.end(), key) != sections.end()) {
    L.error(ko, where, "sweep one key, not a section: e.g. sweep: {" + key + ".<key>: [...]}");
  } else if (!is_known_dotted(key)) {
    L.error(ko, where, unknown_key_message(key));
  } else if (!v.IsSequence()) {
    L.error(vo, where, "expected a list of values to sweep, e.g. [1.2 mm, 1.6 mm], got " + kind_of(v));
  } else if (v.size() == 0) {
    L.error(vo, where, "an empty list gives no variants");
  } else {
    Axis a{key, {}};
    for (const auto& e : v) a.values.push_back(Assign{key, e, ko, L.at(e, vo, from_set), from_set});
    auto same = std::find_if(axes.begin(), axes.end(), [&](const Axis& x) { return x.key == key; });
    if (same != axes.end())
      *same = std::move(a);
    else
      axes.push_back(std::move(a));
  }
}

// The axes of the file's sweep: map; sweep_at becomes the place of its key.
void read_file_axes(Loader& L, const YAML::Node& root, std::vector<Axis>& axes, Origin& sweep_at) {
  const Origin file_origin{L.name, 0, 0};
  for (auto it = root.begin(); it != root.end(); ++it) {
    const YAML::Node k = it->first, v = it->second;
    if (!k.IsScalar() || k.Scalar() != "sweep") continue;
    sweep_at = L.at(k, file_origin, false);
    if (v.IsMap()) {
      for_each_pair(L, v, "sweep.", file_origin, false,
                    [&](const std::string& key, const YAML::Node&, const YAML::Node& val, const Origin& ko,
                        const Origin& vo) { add_axis(L, axes, key, val, ko, vo, false); });
    } else {
      L.error(L.at(v, sweep_at, false), "sweep",
              "expected a map of dotted keys to lists of values, e.g. sweep: {cell.h: [1.2 mm, 1.6 mm]}, got " +
                  kind_of(v));
    }
  }
}

// --set sweep.KEY=[...] (replacing or adding one key) and --set sweep={...} (replacing them
// all) change the axes; the other overrides are returned, for every variant.
std::vector<std::string> read_override_axes(Loader& L, const std::vector<std::string>& overrides,
                                            std::vector<Axis>& axes) {
  std::vector<std::string> rest;
  for (const auto& o : overrides) {
    const Origin so{"--set", 0, 0};
    const auto eq = o.find('=');
    std::string key = eq == std::string::npos ? o : o.substr(0, eq);
    while (!key.empty() && std::isspace(static_cast<unsigned char>(key.back()))) key.pop_back();
    if (key != "sweep" && key.rfind("sweep.", 0) != 0) {
      rest.push_back(o);
      continue;
    }
    YAML::Node node;
    if (eq == std::string::npos) {
      L.error(so, key, "expected key=value, e.g. sweep.cell.h=[1.2 mm, 1.6 mm]");
    } else if (parse_document(L, o.substr(eq + 1), so, key, true, node)) {
      if (key == "sweep") {
        axes.clear();
        if (node.IsMap())
          for_each_pair(L, node, "sweep.", so, true,
                        [&](const std::string& k2, const YAML::Node&, const YAML::Node& val, const Origin& ko,
                            const Origin& vo) { add_axis(L, axes, k2, val, ko, vo, true); });
        else
          L.error(so, key, "expected a map of dotted keys to lists of values, e.g. sweep={cell.h: [1.2 mm, 1.6 mm]}");
      } else {
        add_axis(L, axes, key.substr(6), node, so, so, true);
      }
    }
  }
  return rest;
}

// The rules of the axes as a whole: a swept key is not also overridden (the override would
// silently win or lose), something is swept, and not too much.  Returns the number of variants.
std::size_t check_axes(Loader& L, const std::vector<Axis>& axes, const std::vector<std::string>& rest,
                       const Origin& sweep_at) {
  for (const auto& o : rest) {
    std::string key = o.substr(0, o.find('='));
    while (!key.empty() && std::isspace(static_cast<unsigned char>(key.back()))) key.pop_back();
    for (const auto& a : axes)
      if (key == a.key || (key.rfind("field", 0) == 0 && a.key.rfind("field.", 0) == 0))
        L.error(Origin{"--set", 0, 0}, key,
                "is swept by this scene (" + a.key + "); change its values with --set sweep." + a.key + "=[...]");
  }
  if (axes.empty() && L.diags.empty())
    L.error(sweep_at, "sweep",
            "nothing to sweep; give sweep: {cell.h: [1.2 mm, 1.6 mm]}, or run the scene with `magbeads run`");
  std::size_t total = 1;
  for (const auto& a : axes) {
    total *= a.values.size();
    if (total > 100000) {
      L.error(sweep_at, "sweep", "more than 100000 variants; split the sweep");
      break;
    }
  }
  return total;
}

// Variant v of the Cartesian product (first key slowest): its name and values, and the
// assignments of its swept keys.
SweepVariant variant_values(const std::vector<Axis>& axes, std::size_t v, std::vector<Assign>& choice) {
  SweepVariant var;
  std::size_t rem = v;
  std::vector<std::size_t> idx(axes.size());
  for (std::size_t k = axes.size(); k-- > 0;) {
    idx[k] = rem % axes[k].values.size();
    rem /= axes[k].values.size();
  }
  for (std::size_t k = 0; k < axes.size(); ++k) {
    const Assign& a = axes[k].values[idx[k]];
    choice.push_back(a);
    var.values.push_back(value_text(a.value));
    var.name += (k ? "_" : "") + a.key + "=" + safe_name(var.values.back());
  }
  if (var.name.size() > 200) var.name = var.name.substr(0, 180) + "~" + std::to_string(v);
  return var;
}

// A problem found in the variants: how many had it, in which, and whether it is at one of
// the variant's own values.
struct Found {
  Diagnostic d;
  std::size_t count = 0;
  bool at_value = false;
  std::vector<std::string> variants;
};

// Records the problems of one variant that did not load.
void record_variant_problems(const SceneError& e, const SweepVariant& var, const std::vector<Assign>& choice,
                             std::vector<Found>& found) {
  for (const Diagnostic& d : e.diagnostics) {
    auto f = std::find_if(found.begin(), found.end(), [&](const Found& x) { return x.d.str() == d.str(); });
    if (f == found.end()) {
      found.push_back(Found{d, 0, false, {}});
      f = found.end() - 1;
    }
    ++f->count;
    f->variants.push_back(var.name);
    for (const Assign& a : choice)
      if (a.value_at.file == d.file && a.value_at.line == d.line && a.value_at.col == d.col) f->at_value = true;
  }
}

// Every variant, loaded and checked.
Sweep load_variants(const std::string& text, const std::string& path, const std::vector<std::string>& rest,
                    const std::vector<Axis>& axes, std::size_t total, const Origin& sweep_at, const LoadOptions& opt,
                    std::vector<Found>& found) {
  Sweep sw;
  for (const auto& a : axes) sw.keys.push_back(a.key);
  std::map<std::string, std::string> by_name, by_scene;
  for (std::size_t v = 0; v < total; ++v) {
    std::vector<Assign> choice;
    SweepVariant var = variant_values(axes, v, choice);
    try {
      var.params = load(text, path, rest, &choice, opt);
      for (std::size_t k = 0; k < axes.size(); ++k)
        var.si.push_back(si_value(axes[k].key, var.params, choice[k].value));
      const std::string resolved = resolved_yaml(var.params);
      if (auto [it, fresh] = by_scene.emplace(resolved, var.name); !fresh)
        found.push_back(Found{Diagnostic{sweep_at.file, sweep_at.line, sweep_at.col, "sweep",
                                         "variants " + it->second + " and " + var.name +
                                             " are the same scene; each value of a key must differ"},
                              1,
                              true,
                              {}});
    } catch (const SceneError& e) {
      record_variant_problems(e, var, choice, found);
    }
    if (auto [it, fresh] = by_name.emplace(var.name, var.name); !fresh)
      found.push_back(Found{Diagnostic{sweep_at.file, sweep_at.line, sweep_at.col, "sweep",
                                       "two variants get the folder name " + var.name +
                                           "; make the values differ in more than blanks and punctuation"},
                            1,
                            true,
                            {}});
    sw.variants.push_back(std::move(var));
  }
  return sw;
}

// The problems of the variants as diagnostics: one located at one of a variant's own
// values, or common to every variant, once; the others once per variant, naming it.
std::vector<Diagnostic> variant_diagnostics(const std::vector<Found>& found, std::size_t total) {
  std::vector<Diagnostic> diags;
  for (const Found& f : found) {
    if (f.at_value || f.count == total) {
      diags.push_back(f.d);
    } else {
      for (const auto& name : f.variants) {
        Diagnostic d = f.d;
        d.message += " (in variant " + name + ")";
        diags.push_back(d);
      }
    }
  }
  return diags;
}

}  // namespace

Sweep load_sweep(const std::string& path, const std::vector<std::string>& overrides, const LoadOptions& opt) {
  const std::string text = read_scene_file(path);
  Loader L;
  L.name = path;
  L.sweep_mode = true;
  const Origin file_origin{path, 0, 0};
  const std::vector<Assign> none;

  // The file must parse; if it does not, load() reports it exactly as for a plain scene.
  YAML::Node root;
  if (first_binary_byte(text) != std::string::npos || !parse_document(L, text, file_origin, "", false, root) ||
      !root.IsMap()) {
    load(text, path, overrides, &none, opt);  // throws the file's problems
    throw SceneError({Diagnostic{path, 0, 0, "sweep",
                                 "no sweep: section; give one, e.g. sweep: {cell.h: [1.2 mm, 1.6 mm]}, "
                                 "or run the scene with `magbeads run`"}});
  }

  // The axes: the file's sweep: map, then the --set overrides of it.
  std::vector<Axis> axes;
  Origin sweep_at = file_origin;
  read_file_axes(L, root, axes, sweep_at);
  const std::vector<std::string> rest = read_override_axes(L, overrides, axes);
  const std::size_t total = check_axes(L, axes, rest, sweep_at);
  if (!L.diags.empty()) throw SceneError(std::move(L.diags));

  // Every variant, loaded and checked; every problem of every variant is thrown together.
  std::vector<Found> found;
  Sweep sw = load_variants(text, path, rest, axes, total, sweep_at, opt, found);
  if (!found.empty()) {
    std::vector<Diagnostic> diags = variant_diagnostics(found, total);
    sort_diagnostics(diags, path);
    throw SceneError(std::move(diags));
  }
  return sw;
}

// ---------------------------------------------------------------------------------------
// Panel specs
//
// A panel spec is read by the scene's machinery: its own keys by panel_table() and
// panel_item_table(), each panel's view by read_view() and view_table(), the checks by
// check_table() and check_view(), every problem collected before anything is thrown.

namespace {

std::vector<std::string> key_names(const auto& table, std::initializer_list<const char*> more) {
  std::vector<std::string> names;
  for (const auto& k : table) names.push_back(k.name);
  for (const char* m : more) names.emplace_back(m);
  return names;
}

Diagnostic place_of(const Origin& o, const std::string& key) { return Diagnostic{o.file, o.line, o.col, key, ""}; }

// One entry of panels: a map of panel_item_table() keys and view:.  Appends a PanelItem
// even when the entry is wrong, so that spec.panels[i] is always the spec's panels[i].
void read_panel_item(Loader& L, const YAML::Node& e, const std::string& prefix, const Origin& where, PanelSpec& spec) {
  PanelItem& item = spec.panels.emplace_back();
  const Origin eo = L.at(e, where, false);
  item.view_at = place_of(eo, prefix + ".view");
  if (!e.IsMap()) {
    L.error(eo, prefix, "expected a map with snapshot, view, label, got " + kind_of(e));
    L.failed.insert(prefix);
    return;
  }
  L.origins[prefix] = eo;
  const auto names = key_names(panel_item_table(), {"view"});
  for_each_pair(
      L, e, prefix + ".", where, false,
      [&](const std::string& key, const YAML::Node&, const YAML::Node& val, const Origin& ko, const Origin& vo) {
        const std::string dotted = prefix + "." + key;
        if (key == "view") {
          item.view_at = place_of(vo, dotted);
          if (!read_view(L, val, dotted, vo, false, item.view)) L.failed.insert(dotted);
          return;
        }
        const auto* k = find_key(panel_item_table(), key);
        if (!k) {
          L.error(ko, dotted, unknown_word_message("panel key (" + one_of(names) + ")", key, names, prefix + "."));
          return;
        }
        apply_value(L, *k, item, val, dotted, vo, false, L.base_dir);
        if (key == "snapshot") item.snapshot_at = place_of(vo, dotted);
      });
  if (!L.origins.count(prefix + ".snapshot"))
    L.error(eo, prefix + ".snapshot", "missing (the snapshot file to draw)");
  else if (item.snapshot.empty() && !L.failed.count(prefix + ".snapshot"))
    L.error(L.origins[prefix + ".snapshot"], prefix + ".snapshot", "is empty (the snapshot file to draw)");
}

// The top-level map: panel_table() keys and panels:.
void read_panel_root(Loader& L, const YAML::Node& root, const Origin& file_origin, PanelSpec& spec) {
  const auto names = key_names(panel_table(), {"panels"});
  bool has_panels = false;
  for_each_pair(
      L, root, "", file_origin, false,
      [&](const std::string& key, const YAML::Node&, const YAML::Node& val, const Origin& ko, const Origin& vo) {
        if (key == "panels") {
          has_panels = true;
          L.origins["panels"] = vo;
          if (!val.IsSequence() || val.size() == 0) {
            L.error(vo, "panels",
                    "expected a non-empty list of panels such as [{snapshot: final.xyz, view: {view: top}, "
                    "label: \"(a)\"}], got " +
                        (val.IsSequence() ? std::string("an empty list") : kind_of(val)));
            return;
          }
          std::size_t i = 0;
          for (const auto& e : val) read_panel_item(L, e, "panels[" + std::to_string(i++) + "]", vo, spec);
          return;
        }
        const auto* k = find_key(panel_table(), key);
        if (!k) {
          L.error(ko, key, unknown_word_message("key (" + one_of(names) + ")", key, names, ""));
          return;
        }
        apply_value(L, *k, spec, val, key, vo, false, L.base_dir);
      });
  const Origin top = L.at(root, Origin{L.name, 1, 1}, false);
  if (!L.origins.count("output"))
    L.error(top, "output", "missing (the PNG to write)");
  else if (spec.output.empty() && !L.failed.count("output"))
    L.error(L.origins["output"], "output", "is empty (the PNG to write)");
  if (!has_panels)
    L.error(top, "panels", "missing (a list of panels such as [{snapshot: final.xyz, view: {view: top}}])");
}

PanelSpec load_panel(const std::string& text, const std::string& name) {
  Loader L;
  L.name = name;
  L.doc = "a panel spec";
  L.base_dir = std::filesystem::path(name).parent_path();
  const Origin file_origin{name, 0, 0};
  PanelSpec spec;
  if (!binary_text(L, text)) {
    YAML::Node root;
    if (parse_document(L, text, file_origin, "", false, root)) {
      if (root.IsMap())
        read_panel_root(L, root, file_origin, spec);
      else
        L.error(L.at(root, Origin{name, 1, 1}, false), "",
                "the top level of a panel spec must be a map of " + one_of(key_names(panel_table(), {"panels"})) +
                    ", got " + kind_of(root));
    }
  }
  if (!L.origins.count("columns")) spec.columns = std::max<int>(1, static_cast<int>(spec.panels.size()));
  std::vector<Diagnostic> found;
  check_table(panel_table(), spec, "", found);
  for (std::size_t i = 0; i < spec.panels.size(); ++i)
    check_view(spec.panels[i].view, "panels[" + std::to_string(i) + "].view.", false, found);
  place_diagnostics(L, std::move(found));
  if (!L.diags.empty()) {
    sort_diagnostics(L.diags, name);
    throw SceneError(std::move(L.diags));
  }
  return spec;
}

}  // namespace

PanelSpec load_panel_spec_text(const std::string& text, const std::string& name) { return load_panel(text, name); }

PanelSpec load_panel_spec(const std::string& path) { return load_panel(read_scene_file(path, "panel spec"), path); }

std::vector<std::string> panel_spec_keys() {
  std::vector<std::string> out;
  for (const auto& k : panel_table()) out.push_back(k.name);
  for (const auto& k : panel_item_table()) out.push_back("panels[]." + k.name);
  for (const auto& k : view_table()) out.push_back("panels[].view." + k.name);
  return out;
}

}  // namespace magbeads::sim
