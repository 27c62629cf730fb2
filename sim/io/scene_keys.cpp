// The key tables (scene_keys.hpp): every key of a scene, of a view, of a film (its panels and
// strip charts) and of a panel spec, once.
//
// Adding a scene key: give Params its field (sim/model/params.hpp, with its unit and default)
// and add one line to params_table() below, in the section's block; reading, range checks,
// did-you-mean, resolved_yaml(), same_params() and scene_keys() then know it.  A view key is
// one line of view_table() and serves scenes and panel specs alike.
#include "sim/io/scene_keys.hpp"

#include <algorithm>

#include "sim/model/params.hpp"

namespace magbeads::sim {
namespace scene_detail {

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
      {"output.vtk", Dim::none, any(), MB_REF(output.vtk)},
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

// How a view or a film is filmed: the same fields of ViewSpec and FilmSpec, the last keys of
// both tables.
template <class S>
std::vector<Key<S>> with_filming_keys(std::vector<Key<S>> keys) {
  keys.insert(keys.end(), {
                              {"interval", Dim::time, gt(0), MB_REF(interval)},
                              {"png", Dim::none, any(), MB_REF(png)},
                              {"mp4", Dim::none, any(), MB_REF(mp4)},
                              {"fps", Dim::frequency, gt(0), MB_REF(fps)},
                              {"quality", Dim::none, within(0, 51, false, false), MB_REF(quality)},
                          });
  return keys;
}

const std::vector<Key<ViewSpec>>& view_table() {
  using S = ViewSpec;
  static const std::vector<Key<ViewSpec>> t = with_filming_keys<S>({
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
  });
  return t;
}

// A film's own keys (output.films[i]); its panels: list holds maps of film_panel_table()
// keys plus view: (a map of view_table() keys) or chart: (a map of chart_table() keys).
const std::vector<Key<FilmSpec>>& film_table() {
  using S = FilmSpec;
  static const std::vector<Key<FilmSpec>> t = with_filming_keys<S>({
      {"name", Dim::none, any(), MB_REF(name), {}, Flag::filename},
      {"width", Dim::none, within(0, 16384, false, false), MB_REF(width)},
      {"height", Dim::none, within(0, 16384, false, false), MB_REF(height)},
      {"columns", Dim::none, within(1, 64, false, false), MB_REF(columns)},
      {"padding", Dim::none, within(0, 1000, false, false), MB_REF(padding)},
      {"font_size", Dim::none, within(6, 400, false, false), MB_REF(font_size)},
      {"background", Dim::none, any(), MB_REF(background), {}, Flag::color},
  });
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

// Keys accepted in a scene that are not fields: the two short forms of field.points, and the
// named calibration that sets contact.e_floor and contact.floor_tilt_max.
const std::vector<std::string>& alias_keys() {
  static const std::vector<std::string> a = {"field.b", "field.ramp", "contact.calibration"};
  return a;
}

const std::vector<std::string>& ramp_keys() {
  static const std::vector<std::string> r = {"rate", "to", "start", "from"};
  return r;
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
std::vector<std::string> all_dotted() {
  std::vector<std::string> v;
  for (const auto& k : params_table()) v.push_back(k.name);
  for (const auto& a : alias_keys()) v.push_back(a);
  return v;
}

}  // namespace scene_detail

using namespace scene_detail;

std::vector<std::string> scene_keys() {
  std::vector<std::string> out;
  for (const auto& k : params_table()) {
    if (k.name == "field.points") {
      out.push_back("field.points");
      out.push_back("field.b");
      for (const auto& r : ramp_keys()) out.push_back("field.ramp." + r);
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
    if (k.name == "contact.floor_tilt_max") out.push_back("contact.calibration");
  }
  return out;
}

std::vector<std::string> panel_spec_keys() {
  std::vector<std::string> out;
  for (const auto& k : panel_table()) out.push_back(k.name);
  for (const auto& k : panel_item_table()) out.push_back("panels[]." + k.name);
  for (const auto& k : view_table()) out.push_back("panels[].view." + k.name);
  return out;
}

}  // namespace magbeads::sim
