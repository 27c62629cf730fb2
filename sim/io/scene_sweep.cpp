// Sweep scenes (load_sweep(), is_sweep_scene()).
//
// A sweep scene is a scene with a top-level `sweep:` map of dotted keys to lists of
// values.  load_sweep() reads that map, forms the Cartesian product (first key slowest)
// and loads each variant through load() with its values as if the file gave them at the
// list element's line and column, so every value is checked by the same rules as a plain
// scene.  Every problem of every variant is collected before anything is thrown.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <map>
#include <type_traits>
#include <variant>

#include "sim/io/scene.hpp"
#include "sim/io/scene_assign.hpp"
#include "sim/io/scene_keys.hpp"
#include "sim/io/scene_text.hpp"
#include "sim/io/scene_values.hpp"

namespace magbeads::sim {

using namespace scene_detail;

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

// The most variants a sweep may have.
constexpr std::size_t kMaxVariants = 100000;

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
    if (total > kMaxVariants) {
      L.error(sweep_at, "sweep", "more than " + std::to_string(kMaxVariants) + " variants; split the sweep");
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

  // Every variant of the axes that are well formed, loaded and checked, even when another
  // axis is not (an unknown key, a value that is no list): every problem of the axes and of
  // every variant is thrown together.  Without a good axis the one variant is the file's
  // own scene, so that its problems come out too.
  std::vector<Found> found;
  Sweep sw;
  if (total <= kMaxVariants) sw = load_variants(text, path, rest, axes, total, sweep_at, opt, found);
  if (!L.diags.empty() || !found.empty()) {
    std::vector<Diagnostic> diags = std::move(L.diags);
    for (Diagnostic& d : variant_diagnostics(found, total)) diags.push_back(std::move(d));
    sort_diagnostics(diags, path);
    throw SceneError(std::move(diags));
  }
  return sw;
}

}  // namespace magbeads::sim
