// Reading YAML into assignments with their origins (scene_assign.hpp).
#include "sim/io/scene_assign.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>

#include "sim/io/scene_keys.hpp"
#include "sim/io/scene_text.hpp"

namespace magbeads::sim::scene_detail {

namespace {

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
        } else if (did_you_mean(key, sections)) {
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

}  // namespace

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

}  // namespace magbeads::sim::scene_detail
