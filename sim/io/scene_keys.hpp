// The key tables of scene files and panel specs: the one place a key is added.
//
// One table per struct (params_table() for Params, view_table() for ViewSpec, film_table(),
// film_panel_table() and chart_table() for films, panel_table() and panel_item_table() for
// panel specs) lists every key once: its dotted name, its dimension, its allowed range and
// an accessor to the field.  Parsing (scene_values.cpp), defaults (the fields' own
// initialisers), range checks (scene_check.cpp), did-you-mean suggestions (scene_text.cpp),
// same_params() and resolved_yaml() (scene_write.cpp) all walk these tables, so a new key is
// its field in sim/model/params.hpp and one line in scene_keys.cpp; only a rule between keys
// needs a line of its own in scene_check.cpp.
//
// Private to sim/io: the scene_*.cpp files include it, nothing outside does.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "sim/io/scene.hpp"
#include "sim/io/scene_text.hpp"
#include "sim/io/units.hpp"

namespace magbeads::sim::scene_detail {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The allowed values of a number: [lo, hi], each end open or closed, either end infinite.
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
/// Ranges as the tables write them: anything, > v, >= v, and a range with its ends' kinds.
constexpr Range any() { return Range{}; }
constexpr Range gt(double v) { return Range{v, kInf, true, false}; }
constexpr Range ge(double v) { return Range{v, kInf, false, false}; }
constexpr Range within(double lo, double hi, bool lo_open, bool hi_open) { return Range{lo, hi, lo_open, hi_open}; }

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

/// The field of a key, by its type.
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

/// An extra rule of a key beyond its type and range.
enum class Flag { none, path, any_dim, color, colormap, filename };

/// One key of a table: its name, dimension, range, field, list lengths and extra rule.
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

/// The scene's keys (Params), a view's (ViewSpec: output.views[i], panels[i].view and a
/// film panel's view), a panel spec's own (PanelSpec) and those of one of its panels (PanelItem).
const std::vector<Key<Params>>& params_table();
const std::vector<Key<ViewSpec>>& view_table();
const std::vector<Key<PanelSpec>>& panel_table();
/// A film's own keys (FilmSpec: output.films[i]), those of one of its panels (FilmPanel) and
/// those of a strip chart (ChartSpec: panels[j].chart).
const std::vector<Key<FilmSpec>>& film_table();
const std::vector<Key<FilmPanel>>& film_panel_table();
const std::vector<Key<ChartSpec>>& chart_table();
const std::vector<Key<PanelItem>>& panel_item_table();

/// Keys accepted in a scene that are not fields: the two short forms of field.points
/// (field.b, field.ramp).
const std::vector<std::string>& alias_keys();
/// The keys of a field.ramp map.
const std::vector<std::string>& ramp_keys();

/// The entry of table named name, or null.
template <class S>
const Key<S>* find_key(const std::vector<Key<S>>& table, std::string_view name) {
  for (const auto& k : table)
    if (k.name == name) return &k;
  return nullptr;
}

/// The scene's sections (bead, cell, ...), in table order.
std::vector<std::string> section_names();
/// True for a dotted key of params_table() or an alias.
bool is_known_dotted(const std::string& key);
/// Every dotted key of params_table() and the aliases.
std::vector<std::string> all_dotted();

}  // namespace magbeads::sim::scene_detail
