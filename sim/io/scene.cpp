// The scene loader: YAML text in, a validated Params out, every problem reported at once.
//
// Loading runs in three stages, and collects every problem before throwing:
//   1. collect (scene_assign.cpp): the YAML file (and then the --set overrides) become a
//      flat list of assignments "dotted.key = node", with unknown and duplicated keys
//      reported;
//   2. apply (here, with the conversions of scene_values.cpp): each assignment is converted
//      into its field of a default Params, with type/unit/NaN problems reported at the
//      value's line and column;
//   3. validate() (scene_check.cpp): range and cross-key rules on the assembled Params; each
//      problem is placed at the line of the key it names.
//
// The files of the loader, by role:
//   scene_keys.*    the key tables: the one place a key is added
//   scene_yaml.*    YAML text in, with origins; the loader's state; diagnostics placed
//   scene_assign.*  stage 1, assignments with their origins
//   scene_values.*  the conversions of values with units into fields
//   scene_check.*   stage 3, validation
//   scene_text.*    numbers and quantities in messages, did-you-mean
//   scene_write.cpp the resolved scene written, and two resolved scenes compared
//   scene_sweep.cpp sweep scenes;  scene_panel.cpp  figure panel specs
// yaml-cpp is seen by these files only (scene_yaml.hpp), never outside sim/io.
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "sim/io/scene.hpp"
#include "sim/io/scene_assign.hpp"
#include "sim/io/scene_keys.hpp"
#include "sim/io/scene_values.hpp"
#include "sim/io/snapshot.hpp"
#include "sim/model/idealized.hpp"

namespace magbeads::sim {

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

namespace scene_detail {

namespace {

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
  apply_calibration(L, final_of, p);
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

}  // namespace

// sweep: the swept values of one variant of a sweep (load_sweep()), or null for a plain
// scene, which must not have a sweep: section.
Params load(const std::string& text, const std::string& name, const std::vector<std::string>& overrides,
            const std::vector<Assign>* sweep, const LoadOptions& opt) {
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

}  // namespace scene_detail

Params load_scene_text(const std::string& text, const std::string& name, const std::vector<std::string>& overrides,
                       const LoadOptions& opt) {
  return scene_detail::load(text, name, overrides, nullptr, opt);
}

Params load_scene(const std::string& path, const std::vector<std::string>& overrides, const LoadOptions& opt) {
  const std::string text = scene_detail::read_scene_file(path);
  // A zero-byte or blank file is a failed copy far more often than a wish for every default
  // (the paper's whole 20 s main case).
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw SceneError({Diagnostic{path, 0, 0, "", "the scene file is empty; write {} to run every default"}});
  return scene_detail::load(text, path, overrides, nullptr, opt);
}

}  // namespace magbeads::sim
