// Validation (scene.hpp validate(), scene_check.hpp): each key against its table entry, then
// the rules between keys, one function per part of the model, each problem at its key.
#include "sim/io/scene_check.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <numeric>
#include <type_traits>
#include <variant>

#include "sim/io/scene.hpp"
#include "sim/io/scene_text.hpp"
#include "sim/model/columns.hpp"
#include "sim/model/idealized.hpp"
#include "sim/physics/stability.hpp"

namespace magbeads::sim {

namespace scene_detail {

namespace {

// The colour names render::parse_color() knows (sim/model/params.hpp).
const std::vector<std::string>& known_color_names() {
  static const std::vector<std::string> n = [] {
    std::vector<std::string> v;
    for (const NamedColor& c : kColorNames) v.emplace_back(c.name);
    return v;
  }();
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

}  // namespace

// The range and value rules of every key of table; file_stems: also that Flag::filename
// values can name a file (views name their movies, panels' views name nothing).
template <class S>
void check_table(const std::vector<Key<S>>& table, const S& cs, const std::string& prefix, std::vector<Diagnostic>& out,
                 bool file_stems) {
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
                if (auto best = did_you_mean(v, maps)) msg += "; did you mean `" + *best + "`?";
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

template void check_table(const std::vector<Key<Params>>&, const Params&, const std::string&, std::vector<Diagnostic>&,
                          bool);
template void check_table(const std::vector<Key<PanelSpec>>&, const PanelSpec&, const std::string&,
                          std::vector<Diagnostic>&, bool);

}  // namespace scene_detail

using namespace scene_detail;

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
  const bool area_ok = a_ok && p.cell.lx > 0 && p.cell.ly > 0 && std::isfinite(p.cell.lx * p.cell.ly);
  if (area_ok && p.init.n >= 1) {
    const double per_layer = std::floor(0.9 * p.cell.lx * p.cell.ly / (a * a * std::sqrt(3.0) / 2.0));
    const std::string packing = num(per_layer, 12) + " per layer, 90% of hexagonal close packing of " +
                                show(p.cell.lx, Dim::length) + " x " + show(p.cell.ly, Dim::length);
    if (gap_ok) {
      const double layers = 1.0 + std::floor((gap - a) / (a * std::sqrt(2.0 / 3.0)));
      const double cap = per_layer * layers;
      if (static_cast<double>(p.init.n) > cap)
        add("init.n", std::to_string(p.init.n) + " beads do not fit: at most " + num(cap, 12) + " (" + packing +
                          ", times " + num(layers, 6) + " layer(s) in the gap h - xi = " + show(gap, Dim::length) +
                          ")");
    } else if (std::isfinite(gap) && per_layer >= 1 && static_cast<double>(p.init.n) > per_layer) {
      // The gap holds no bead (reported above), but a count that needs more than one layer
      // is a problem of its own: say which gap would hold it, so both are fixed in one go.
      const double layers = std::ceil(static_cast<double>(p.init.n) / per_layer);
      const double need = p.cell.sandpaper_thickness + a + (layers - 1.0) * a * std::sqrt(2.0 / 3.0);
      add("init.n", std::to_string(p.init.n) + " beads do not fit in one layer (" + packing + "); " + num(layers, 6) +
                        " layers need h >= " + show(need, Dim::length, 4));
    }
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
    if (auto best = did_you_mean(c.column, names)) msg += "; did you mean `" + *best + "`?";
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

}  // namespace magbeads::sim
