// Figure panel specs (load_panel_spec(), `magbeads panel`).
//
// A panel spec is read by the scene's machinery: its own keys by panel_table() and
// panel_item_table(), each panel's view by read_view() and view_table(), the checks by
// check_table() and check_view(), every problem collected before anything is thrown.
#include <algorithm>
#include <filesystem>
#include <initializer_list>

#include "sim/io/scene.hpp"
#include "sim/io/scene_check.hpp"
#include "sim/io/scene_keys.hpp"
#include "sim/io/scene_text.hpp"
#include "sim/io/scene_values.hpp"

namespace magbeads::sim {

using namespace scene_detail;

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

// The spec in text as far as it reads; every problem, in line order, in problems.
PanelSpec read_panel(const std::string& text, const std::string& name, std::vector<Diagnostic>& problems) {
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
  sort_diagnostics(L.diags, name);
  for (Diagnostic& d : L.diags) problems.push_back(std::move(d));
  return spec;
}

PanelSpec load_panel(const std::string& text, const std::string& name) {
  std::vector<Diagnostic> problems;
  PanelSpec spec = read_panel(text, name, problems);
  if (!problems.empty()) throw SceneError(std::move(problems));
  return spec;
}

}  // namespace

PanelSpec load_panel_spec_text(const std::string& text, const std::string& name) { return load_panel(text, name); }

PanelSpec load_panel_spec(const std::string& path) { return load_panel(read_scene_file(path, "panel spec"), path); }

PanelSpec read_panel_spec(const std::string& path, std::vector<Diagnostic>& problems) {
  std::string text;
  try {
    text = read_scene_file(path, "panel spec");
  } catch (const SceneError& e) {
    problems.insert(problems.end(), e.diagnostics.begin(), e.diagnostics.end());
    return {};
  }
  return read_panel(text, path, problems);
}

}  // namespace magbeads::sim
